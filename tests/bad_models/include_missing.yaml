# expect: 5:3 model.bicycle cannot read included file no_such_bicycle.yaml
schema_version: 1
model:
  type: BicycleRider
  bicycle: {file: no_such_bicycle.yaml}
  name: bicycle_rider
