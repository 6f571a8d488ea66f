duration: 5
model: {home: models/nope_home.yaml}
