# expect: 4:3
# message: unknown key 'section.dt' (did you mean 'solver.dt'?)
section:
  dt: 1.0e-3
