# expect: 9:1 null unknown key 'null' (allowed keys: schema_version, description, model, gravity, loads,
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
null: x
