extends: d6.yaml
name: d5
