# expect: spring_zero_stiffness.yaml:4:44: key 'ik.spring.stiffness[2]': value 0 is out of range
duration: 5
ik:
  spring: {force: 1, stiffness: [100, 100, 0, 1, 1, 1]}
