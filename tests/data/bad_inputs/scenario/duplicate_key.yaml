duration: 5
duration: 6
