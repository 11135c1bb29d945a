# expect: 3:9 model.type FlatGround 'ground' has no coordinates or speeds: nothing in the model moves (a model is e.g. a WhippleBicycle, a BicycleRider or a Rol
schema_version: 1
model: {type: FlatGround, name: ground}
