# expect: 5:7
# message: invalid YAML: end of sequence flow not found | expected a ']' closing the list
motion:
  free: [x, z
solver:
  dt: 1.0e-3
