# expect: 17:5 parameters[0].include_rider Input should be a valid boolean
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
parameters:
  - bicycle: Benchmark
    include_rider: "yes"
