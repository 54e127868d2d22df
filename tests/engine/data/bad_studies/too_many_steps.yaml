# expect: 5:32
# message: solver.t_end / solver.dt = 1e+09 / 1e-12 = 1e+21 steps, over limits.max_steps = 1000000 | expected fewer steps
# the issue's dt: 1e-12, t_end: 1e9 (the plan printed -9223372036854775808 steps)
base:
  solver: {dt: 1.0e-12, t_end: 1.0e9}
sweep:
  grid: {flow.u_inf: [5.0]}
