# expect: 19:5 loads[0].magnitude the constant power 9**387420489 is about 10**369693100, beyond 10**300: numbers in a
schema_version: 1
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
  load_groups:
    - {type: SteerTorque, name: steer}
loads:
  - type: force
    point: rear_frame.saddle
    direction: rear_frame.wheel_hub.axis
    magnitude: 9**9**9**9
