# expect: 8:9 (file) YAML syntax error: found undefined alias 'nothing'
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: *nothing
