duration: 5
phases:
  - name: "approach\r"
    duration: 2
    primary: {type: hold, at: phase_start}
