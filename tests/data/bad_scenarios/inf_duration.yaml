# expect: inf_duration.yaml:2:11: key 'duration': '.inf' is not a number
duration: .inf
