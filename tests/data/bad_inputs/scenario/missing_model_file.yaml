duration: 1
model: {mjcf: models/nope.xml}
