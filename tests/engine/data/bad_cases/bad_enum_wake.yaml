# expect: 4:9
# message: solver.wake has unknown value 'frea' (did you mean 'free'?) | expected one of free, flat
solver:
  wake: frea
