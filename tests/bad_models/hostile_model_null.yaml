# expect: 3:1 model expected a mapping (key: value), not nothing (null)
schema_version: 1
model:
