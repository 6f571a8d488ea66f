# expect: key 'trajectory': phase 'a' follows 'trajectory', but the scenario defines none
duration: 5
phases:
  - {name: a, primary: trajectory}
