# expect: dt_too_large.yaml:4:7: key 'control.dt': value 0.5 is out of range
duration: 5
control:
  dt: 0.5
