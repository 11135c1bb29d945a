# yaml-language-server: $schema=../schemas/brim-model.schema.json
# A full rider on the Browser: legs on the pedals (cranks turned by the rear wheel),
# spherical hips and shoulders, pin elbows, knees and ankles, on a seat that lets the
# pelvis lean sideways, hands on the grips. The cranks and the lean axis are not
# measured; their values are given here.
schema_version: 1
description: Full rider with legs, cranks, pedals, hand grips and a side-lean seat.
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
    cranks: {type: MasslessCranks, name: cranks}
    load_groups:
      - {type: SteerTorque, name: steer}
      - {type: RearWheelDriveTorque, name: drive}
  rider:
    type: Rider
    name: rider
    pelvis: {type: PlanarPelvis, name: pelvis}
    torso: {type: PlanarTorso, name: torso}
    left_arm: {type: PinElbowStickLeftArm, name: left_arm}
    right_arm: {type: PinElbowStickRightArm, name: right_arm}
    left_leg: {type: TwoPinStickLeftLeg, name: left_leg}
    right_leg: {type: TwoPinStickRightLeg, name: right_leg}
    sacrum: {type: FixedSacrum, name: sacrum}
    left_shoulder: {type: SphericalLeftShoulder, name: left_shoulder}
    right_shoulder: {type: SphericalRightShoulder, name: right_shoulder}
    left_hip: {type: SphericalLeftHip, name: left_hip}
    right_hip: {type: SphericalRightHip, name: right_hip}
  seat:
    type: SideLeanSeat
    name: seat
    load_groups: [{type: SideLeanSeatSpringDamper, name: lean}]
  hand_grips: {type: HolonomicHandGrips, name: hand_grips}
  pedals: {type: HolonomicPedals, name: pedals}
parameters:
  - bicycle: Browser
    rider: Jason
  - values:
      bicycle_gear_ratio: 2.0
      cranks_radius: 0.17
      cranks_offset: 0.15
      seat_alpha: -0.7
