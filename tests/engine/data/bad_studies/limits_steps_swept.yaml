# expect: 8:25
# message: over limits.max_steps = 100 | (case #1 of the sweep: solver.t_end = 1.0 | expected fewer steps
limits: {max_steps: 100}
base:
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    solver.t_end: [0.1, 1.0]
