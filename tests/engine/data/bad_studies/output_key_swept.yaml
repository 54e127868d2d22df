# expect: 8:5
# message: 'output.wake_every' cannot be swept: it does not change a case (output cadence and kernel threads are not part of a case's id) | expected a key that defines the physics or numerics of a case; set it in base
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    output.wake_every: [1, 10]
