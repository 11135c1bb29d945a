# expect: 6:11 (file) YAML syntax error
schema_version: 1
model:
  type: WhippleBicycle
  name: [bike
parameters: []
