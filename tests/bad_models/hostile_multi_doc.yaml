# expect: 9:1 (file) YAML syntax error: but found another document (expected a single document in the stream)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
---
schema_version: 1
