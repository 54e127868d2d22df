# expect: 4:12
# message: solver.threads is out of the range of an int, got '99999999999'
solver:
  threads: 99999999999
