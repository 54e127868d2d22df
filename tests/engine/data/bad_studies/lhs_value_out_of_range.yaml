# expect: 10:19
# message: section.mu must be > 0, got -0.09470769262024287 | in case #2 | lhs sample 2 within the bounds at 10:19 | expected a finite number > 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  lhs:
    samples: 4
    bounds:
      section.mu: [-0.1, 0.1]
