duration: 5
model: {mjcf: models/duet_scene.xml, sdf: models/duet.sdf}
