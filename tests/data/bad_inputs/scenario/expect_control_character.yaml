duration: 5
expect:
  - "samples_outside_band.reference == 0\r"
