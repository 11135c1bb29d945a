# expect: 9:65 simulation.inputs.tire_Fx.file time series /dev/zero is not a regular file (a folder, FIFO, device or socket)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
simulation: {duration: 1, inputs: {tire_Fx: {type: time_series, file: /dev/zero, column: a}}}
