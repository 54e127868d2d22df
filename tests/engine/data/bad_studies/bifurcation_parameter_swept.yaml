# expect: 8:14
# message: bifurcation.parameter 'flow.u_inf' is also swept
base:
  motion: {type: aeroelastic}
sweep:
  grid: {flow.u_inf: [10.0, 12.0]}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  settle: {max_time: 10.0}
