# expect: 10:39 model.front_wheel.name name 'wheel' is already used
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: wheel}
  front_wheel: {type: KnifeEdgeWheel, name: wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
