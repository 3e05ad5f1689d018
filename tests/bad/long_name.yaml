# A component name of 129 characters (at most 128).
name: long
components:
  ccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccc: {type: chamber, V: 1 l}
