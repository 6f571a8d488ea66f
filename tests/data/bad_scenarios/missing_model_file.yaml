# expect: missing_model_file.yaml:3:15: key 'model.mjcf': no such file
duration: 1
model: {mjcf: models/nope.xml}
