# expect: 3:29
# message: solver.t_end must be finite, got '-.inf'
solver: {dt: 1.0e-3, t_end: -.inf}
