extends: d2.yaml
name: d1
