# expect: 21:5 sweep.grid.rear_frame_trail 'rear_frame_trail' is not a parameter of the equations of motion, nor used in 'set'; did you mean 'rear_frame_l2' or 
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
sweep:
  compute: eigenvalues
  speeds: 1:2:1
  grid:
    rear_frame_trail: [0.05, 0.08]
