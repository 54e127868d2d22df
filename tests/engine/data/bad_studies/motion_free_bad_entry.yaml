# expect: 8:31
# message: motion.free has unknown entry 'beta' | in case #1 | expected a list of distinct entries of x, z, alpha (e.g. [x, alpha], or [] for none)
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    motion.free: [[x, z], [z, beta]]
