# expect: bad_scenarios/unknown_top_key.yaml:3:1: key 'durration': unknown key
duration: 5
durration: 5
