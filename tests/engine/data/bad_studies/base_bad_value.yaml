# expect: 5:12
# message: section.chord must be > 0, got -1.0 | in case #0 | expected a finite number > 0
base:
  section:
    chord: -1.0
sweep:
  grid: {flow.u_inf: [5.0]}
