# expect: 15:11 gravity.symbol wheel_r is already a symbol of the model (Radius of the wheel.); give gravity its own
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters:
  - values:
      wheel_mass: 1.23
      wheel_r: 0.45
      wheel_ixx: wheel_mass * wheel_r**2 / 4
      wheel_iyy: wheel_mass * wheel_r**2 / 2
gravity: {symbol: wheel_r}
