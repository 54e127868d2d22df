# expect: 5:16
# message: solver.dt must be <= solver.t_end, got dt = 0.005 > t_end = 0.0001 | in case #1 | expected a time step no longer than the run
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    solver.t_end: [0.05, 1.0e-4]
