# expect: 4:1
# message: the sweep makes 4 cases (the product of its factors), over limits.max_cases = 3 | expected a smaller sweep
limits: {max_cases: 3}
sweep:
  grid: {flow.u_inf: [1.0, 2.0], section.mu: [0.05, 0.1]}
