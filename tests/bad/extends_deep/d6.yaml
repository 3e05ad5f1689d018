extends: d7.yaml
name: d6
