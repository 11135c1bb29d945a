# expect: 2:1 schema_version schema_version must be 1
schema_version: 2
model:
  type: FlatGround
  name: ground
