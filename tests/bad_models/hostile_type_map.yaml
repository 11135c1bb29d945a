# expect: 7:11 model.wheel.type unknown type "{'a': 1}" (types that fit here: KnifeEdgeWheel, ToroidalWheel) ('brim
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: {a: 1}, name: wheel}
  tire: {type: InContactTire, name: tire}
