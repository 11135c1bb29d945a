# expect: 10:16 model.rear_wheel.type type 'FlatGround' does not fit here
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_wheel: {type: FlatGround, name: second_ground}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
