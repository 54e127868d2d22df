# expect: 5:1
# message: a bifurcation map needs an aeroelastic case
base:
  motion: {type: prescribed}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  settle: {max_time: 10.0}
