# expect: 9:9 loads[0] expected a mapping (key: value), not nothing (null)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
loads: [null, 1]
