# expect: 4:10
# message: section.sigma must be > 0, got 0
section:
  sigma: 0
