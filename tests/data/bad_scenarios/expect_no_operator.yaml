# expect: expect_no_operator.yaml:4:5: key 'expect.0': no comparison
duration: 5
expect:
  - samples_outside_band.reference
