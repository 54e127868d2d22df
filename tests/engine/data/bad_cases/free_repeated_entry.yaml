# expect: 6:7
# message: motion.free lists 'z' twice
motion:
  free:
    - z
    - z
