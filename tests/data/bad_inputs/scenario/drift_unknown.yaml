duration: 5
ik: {drift: finite_difference}
