# Nine models deep, one more than the 8 that 'extends:' allows.
extends: extends_deep/d1.yaml
name: deep9
