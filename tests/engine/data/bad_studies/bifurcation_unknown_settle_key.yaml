# expect: 8:28
# message: unknown key 'cycle' in bifurcation.settle | did you mean 'cycles'?
base:
  motion: {type: aeroelastic}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  settle: {max_time: 10.0, cycle: 4}
