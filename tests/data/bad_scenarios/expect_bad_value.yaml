# expect: expect_bad_value.yaml:4:5: key 'expect.0': '[abc]]' is not a number or a list of numbers
duration: 5
expect:
  - samples_outside_band.reference <= [abc]]
