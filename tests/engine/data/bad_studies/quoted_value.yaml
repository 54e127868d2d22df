# expect: 8:20
# message: flow.u_inf must be a number, got the quoted string '12.0' | in case #0 | expected a finite number >= 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  list:
    - {flow.u_inf: "12.0"}
