# expect: duplicate_key.yaml:3:1: key 'duration': duplicate key
duration: 5
duration: 6
