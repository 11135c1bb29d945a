# expect: 4:1 (file) YAML syntax error: expected ',' or ']', but got '<stream end>'
values:
  rw: [0.3
