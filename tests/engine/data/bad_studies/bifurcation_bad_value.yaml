# expect: 7:18
# message: flow.u_inf
base:
  motion: {type: aeroelastic}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, -3.0]
  settle: {max_time: 10.0}
