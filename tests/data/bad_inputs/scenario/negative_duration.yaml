duration: -1
