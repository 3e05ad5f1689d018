extends: d9.yaml
name: d8
