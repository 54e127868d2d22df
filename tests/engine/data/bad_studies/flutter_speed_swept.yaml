# expect: 6:10
# message: flow.u_inf is swept in a flutter study | expected the other parameters in the sweep
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
sweep:
  grid: {flow.u_inf: [20.0, 25.0]}
flutter: {speed: {min: 20.0, max: 30.0}}
