# expect: 8:41
# message: logspace of 'solver.vortex_core': stop exponent must be finite, got '.inf' | expected a finite number
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    solver.vortex_core: {logspace: [-3, .inf, 3]}
