# expect: 5:40
# message: section.nonlinear.alpha.cubic must be finite, got '-.inf' (in base, where the sweep overrides it)
base:
  flow: {u_inf: 10.0}
  section: {nonlinear: {alpha: {cubic: -.inf}}}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  list:
    - {section.nonlinear.alpha.cubic: 1.0}
