# expect: 4:10
# message: flow.u_inf must be a number, got a map | expected a finite number >= 0
flow:
  u_inf: {value: 10}
