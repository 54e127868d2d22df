# expect: 6:10
# message: cannot set 'flow.u_inf': 'flow' is '3', not a map | expected base to have maps where the swept key's groups are
base:
  flow: 3
sweep:
  grid: {flow.u_inf: [5.0]}
