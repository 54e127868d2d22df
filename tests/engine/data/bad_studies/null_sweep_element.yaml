# expect: 7:17
# message: value 0 of 'solver.dt' is empty | expected a value for every element of the list
base:
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    solver.dt: [null, 1.0e-2]
