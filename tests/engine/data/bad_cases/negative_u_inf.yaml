# expect: 4:10
# message: flow.u_inf must be >= 0, got -5
flow:
  u_inf: -5
