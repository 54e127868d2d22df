# expect: 9:5
# message: zip: 'section.sigma' has 3 values but 'section.mu' (at 8:5) has 2 | expected the same number of values for every key of a zip group
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  zip:
    section.mu: [0.05, 0.1]
    section.sigma: [0.1, 0.2, 0.3]
