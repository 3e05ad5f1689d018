extends: d5.yaml
name: d4
