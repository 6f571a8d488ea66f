# expect: wrong_type_duration.yaml:2:11: key 'duration': 'ten' is not a number
duration: ten
