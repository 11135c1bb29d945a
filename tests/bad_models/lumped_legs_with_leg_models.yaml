# expect: 19:48 model.rider.pelvis.lumped_legs PlanarPelvis 'pelvis' has the legs lumped in (lumped_legs), so rider 'rider' cannot also model them: remove left_leg, right_leg, left_hip, right_hip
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
    left_leg: {type: TwoPinStickLeftLeg, name: left_leg}
    right_leg: {type: TwoPinStickRightLeg, name: right_leg}
    left_hip: {type: SphericalLeftHip, name: left_hip}
    right_hip: {type: SphericalRightHip, name: right_hip}
  seat: {type: FixedSeat, name: seat, symbols: {yaw: 0, roll: 0, pitch: -0.7}}
parameters:
  - {bicycle: Browser, rider: Jason}
