extends: d8.yaml
name: d7
