# expect: 9:5
# message: unknown key 'bound' in lhs (did you mean 'bounds'?) | expected one of the keys samples, seed, bounds
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  lhs:
    samples: 4
    bound: {flow.u_inf: [5.0, 10.0]}
