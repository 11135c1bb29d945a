# expect: 21:10 simulation.animation.vectors[0].point has no attribute 'sadle'; did you mean 'saddle'?
schema_version: 1
description: Benchmark Whipple bicycle (Meijaard et al. 2007).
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
simulation:
  duration: 1.0
  inputs: {steer_T: {type: constant, value: 0}}
  animation:
    vectors:
      - {point: rear_frame.sadle, direction: rear_frame.wheel_hub.axis}
