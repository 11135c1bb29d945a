# expect: 8:15 model.rear_tire.type unknown type 'NonHolonomicTyre'; did you mean 'NonHolonomicTire'?
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  rear_tire: {type: NonHolonomicTyre, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
