# expect: 17:5 loads[0].magnitude only the functions
schema_version: 1
model:
  type: WhippleBicycle
  name: bike
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
loads:
  - type: force
    point: rear_frame.saddle
    direction: rear_frame.wheel_hub.axis
    magnitude: "__import__('os').system('touch BRIM_PWNED')"
