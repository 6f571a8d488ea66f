# expect: substeps_fraction.yaml:4:13: key 'control.substeps': expected an integer
duration: 5
control:
  substeps: 1.5
