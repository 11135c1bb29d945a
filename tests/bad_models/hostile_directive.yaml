# expect: 12:14 description YAML tag 'tag:evil.com,2000:foo' is not allowed: model files are plain data
%YAML 1.1
%TAG !x! tag:evil.com,2000:
---
schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
description: !x!foo bar
