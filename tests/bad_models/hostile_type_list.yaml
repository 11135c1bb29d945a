# expect: 4:3 model.type unknown type "['RollingDisc']"; did you mean 'RollingDisc'? (types that fit here:
schema_version: 1
model:
  type: [RollingDisc]
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
