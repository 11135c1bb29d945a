# expect: 3:1 model expected a mapping (key: value), not a list
schema_version: 1
model: []
