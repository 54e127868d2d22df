# expect: 3:30
# message: limits.max_case_memory_mb must be > 0, got -1.0
limits: {max_case_memory_mb: -1.0}
sweep:
  grid: {flow.u_inf: [1.0, 2.0]}
