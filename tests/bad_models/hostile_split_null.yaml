# expect: 9:9 split.u_dependent expected a list, not nothing (null)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
split: {u_dependent: null}
