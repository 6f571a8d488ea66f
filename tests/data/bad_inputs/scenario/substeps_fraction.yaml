duration: 5
control:
  substeps: 1.5
