# expect: 9:7
# message: zip group is empty | expected a map of dotted case keys to lists of one length, e.g. {a.b: [1, 2], c.d: [3, 4]}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  zip:
    - {section.mu: [0.05]}
    - {}
