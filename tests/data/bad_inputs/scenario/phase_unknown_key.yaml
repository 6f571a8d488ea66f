duration: 5
phases:
  - name: a
    duration: 1
    primary: hold
    secundary: hold
  - {name: b}
