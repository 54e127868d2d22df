# expect: 6:14
# message: bifurcation.parameter 'flow.u_infinity' is not a case key
base:
  motion: {type: aeroelastic}
bifurcation:
  parameter: flow.u_infinity
  values: [20.0, 28.0]
  settle: {max_time: 10.0}
