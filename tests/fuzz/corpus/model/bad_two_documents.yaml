# Two YAML documents in one model file.
name: one
components:
  ch: {type: chamber, V: 1 l}
---
name: two
