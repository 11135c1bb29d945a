# yaml-language-server: $schema=../schemas/brim-model.schema.json
# The benchmark bicycle (Meijaard et al. 2007) with its trail swept: 'brim sweep' finds the
# weave and capsize speeds at each trail. The trail c enters Moore's parameters through
# d1, d2 and d3 (wheelbase w = 1.02, steer axis tilt lambda = pi/10, wheel radii 0.3 and
# 0.35 kept; c = 0.08 is the benchmark itself).
schema_version: 1
description: Benchmark Whipple bicycle, trail against speed.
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
parameters:
  - bicycle: Benchmark
sweep:
  compute: eigenvalues
  speeds: 0:10:0.25
  grid:
    trail: {start: 0.0, stop: 0.16, count: 9}
  set:
    rear_frame_d1: cos(pi/10) * (1.02 + trail - 0.3 * tan(pi/10))
    front_frame_d3: -cos(pi/10) * (trail - 0.35 * tan(pi/10))
    front_frame_d2: (0.3 + rear_frame_d1 * sin(pi/10) - 0.35 + front_frame_d3 * sin(pi/10)) / cos(pi/10)
