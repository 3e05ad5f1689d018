extends: d4.yaml
name: d3
