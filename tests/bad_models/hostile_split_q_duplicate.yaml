# expect: 10:26 split.q_dependent[1] 'disc_q5' is listed twice (also at q_dependent[0])
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
split:
  q_dependent: [disc_q5, disc_q5]
