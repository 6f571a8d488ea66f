duration: 5
phases: []
