# A valving variant of the monotube: the same damper with a softer rebound
# stack (one 0.20 mm disc fewer) and the bleed opened to 20 clicks. Only
# what changes is written; the rest comes from the base model.
extends: ../monotube.yaml
name: monotube_soft_rebound
components:
  rebound_stack:
    discs: "34x0.20*4,32x0.20,30x0.25,26x0.25,23x0.25,20x0.25,18x0.25"
  bleed: {clicks: 20}
