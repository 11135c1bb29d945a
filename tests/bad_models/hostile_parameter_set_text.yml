# expect: 1:1 schema_version missing required key 'schema_version'
values:
  rw: 0.3
  rR: big
