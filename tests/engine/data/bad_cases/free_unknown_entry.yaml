# expect: 5:13
# message: motion.free has unknown entry 'theta' | expected a list of distinct entries of x, z, alpha
motion:
  type: aeroelastic
  free: [x, theta]
