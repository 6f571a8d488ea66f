duration: 5
? [a, b]
: 1
