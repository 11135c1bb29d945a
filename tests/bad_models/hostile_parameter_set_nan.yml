# expect: 4:7 values.rR '.nan' is not a finite number (YAML reads it as nan); numbers in a model file must be
values:
  rw: 0.3
  rR: .nan
