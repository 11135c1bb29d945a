# expect: 9:11 gravity.symbol Input should be a valid string: YAML reads 1 as a number; quote it ('1') to mean the text
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
gravity: {symbol: 1}
