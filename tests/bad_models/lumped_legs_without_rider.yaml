# expect: 22:5 parameters[0].bicycle Pelvis 'pelvis' needs a rider on Browser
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
  - bicycle: Browser            # no rider: the legs (and the pelvis) have no data
