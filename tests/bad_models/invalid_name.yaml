# expect: 5:3 model.name 'my bike' is not a valid name
schema_version: 1
model:
  type: FlatGround
  name: my bike
