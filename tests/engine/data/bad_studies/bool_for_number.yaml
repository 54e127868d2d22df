# expect: 8:24
# message: section.mu must be a number, got the boolean 'true' | in case #1 | expected a finite number > 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    section.mu: [0.05, true]
