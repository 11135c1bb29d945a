# expect: 9:11 gravity.direction ReferenceFrame wheel_frame has no attribute '__class__' (attributes: x, y, z)
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
gravity: {direction: '-wheel.frame.__class__'}
