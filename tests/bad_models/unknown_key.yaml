# expect: 8:3 model.rear_whel unknown key 'rear_whel'; did you mean 'rear_wheel'
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  rear_whel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
