duration: 5
faults:
  model_error: {mass_scale: 0, payload: 0.5}
