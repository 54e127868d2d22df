# expect: 4:16
# message: solver.vortex_core must be >= 0, got -1e-3
solver:
  vortex_core: -1e-3
