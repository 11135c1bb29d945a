# expect: 4:1 (file) YAML syntax error: did not find expected ',' or ']'
values:
  rw: [0.3
