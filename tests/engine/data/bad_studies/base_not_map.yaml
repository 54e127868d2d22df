# expect: 3:7
# message: base must be a case (a map), got '5' | expected a map with the keys of a case file
base: 5
sweep:
  grid: {flow.u_inf: [5.0]}
