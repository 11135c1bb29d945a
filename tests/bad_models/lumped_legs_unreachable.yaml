# expect: 22:5 parameters[0].bicycle the left foot cannot reach the bottom bracket
schema_version: 1
model:
  type: BicycleRider
  name: bicycle_rider
  bicycle:
    type: WhippleBicycle
    name: bicycle
    ground: {type: FlatGround, name: ground}
    rear_frame: {type: RigidRearFrame, name: rear_frame}
    front_frame: {type: RigidFrontFrame, name: front_frame}
    rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
    front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
    rear_tire: {type: NonHolonomicTire, name: rear_tire}
    front_tire: {type: NonHolonomicTire, name: front_tire}
  rider:
    type: Rider
    name: rider
    pelvis: {type: PlanarPelvis, name: pelvis, lumped_legs: true}
  seat: {type: FixedSeat, name: seat, symbols: {yaw: 0, roll: 0, pitch: -0.7}}
parameters:
  - bicycle: Browser
    rider: Jason
  - values: {rear_frame_l_bbz: 1.5}   # the bottom bracket 1.5 m below the rear hub
