# expect: 6:1
# message: the sweep has more than 10000000 cases | expected at most 10000000 cases
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [1.0, 2.0, 1000]}
    section.mu: {linspace: [0.01, 0.1, 1000]}
    section.sigma: {linspace: [0.01, 0.1, 1000]}
