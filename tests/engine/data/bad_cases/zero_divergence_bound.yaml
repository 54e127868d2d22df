# expect: 5:12
# message: solver.divergence.max_H must be > 0, got 0
solver:
  divergence:
    max_H: 0
