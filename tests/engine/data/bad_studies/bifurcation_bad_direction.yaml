# expect: 8:14
# message: bifurcation.direction must be up, down or up_down, got 'both'
base:
  motion: {type: aeroelastic}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  direction: both
  settle: {max_time: 10.0}
