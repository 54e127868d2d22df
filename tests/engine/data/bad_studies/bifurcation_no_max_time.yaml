# expect: 8:3
# message: bifurcation.settle has no max_time
base:
  motion: {type: aeroelastic}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  settle: {cycles: 4}
