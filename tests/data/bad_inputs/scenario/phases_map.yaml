duration: 5
phases: {name: a}
