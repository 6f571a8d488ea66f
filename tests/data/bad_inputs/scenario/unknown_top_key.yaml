duration: 5
durration: 5
