extends: d3.yaml
name: d2
