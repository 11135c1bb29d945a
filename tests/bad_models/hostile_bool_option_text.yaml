# expect: 8:43 model.tire.no_lateral_slip Input should be a valid boolean
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire, no_lateral_slip: 'yes'}
