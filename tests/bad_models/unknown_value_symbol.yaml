# expect: 16:7 parameters[1].values.rear_frame_dd1 unknown symbol 'rear_frame_dd1'; did you mean 'rear_frame_d1'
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
parameters:
  - bicycle: Benchmark
  - values:
      rear_frame_dd1: 0.9
