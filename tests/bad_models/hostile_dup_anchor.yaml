# expect: 10:4 (file) YAML syntax error: found duplicate anchor 'x' (first at line 9): give each anchor its own
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
a: &x 1
b: &x 2
c: *x
