# expect: 9:33 parameters[0].data /dev/zero is not a BicycleParameters data folder (it has no 'bicycles' folder).
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
parameters: [{bicycle: Browser, data: /dev/zero}]
