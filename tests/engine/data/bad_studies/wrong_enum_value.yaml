# expect: 8:25
# message: solver.wake has unknown value 'curly' | in case #1 | expected one of free, flat
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    solver.wake: [free, curly]
