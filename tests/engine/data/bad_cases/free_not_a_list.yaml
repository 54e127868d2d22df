# expect: 4:9
# message: motion.free must be a list, got 'alpha'
motion:
  free: alpha
