# expect: 9:17 (file) YAML syntax error: found invalid Unicode character escape code
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
description: "\ud800"
