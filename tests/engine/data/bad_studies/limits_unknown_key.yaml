# expect: 3:10
# message: unknown key 'max_step' in limits (did you mean 'max_steps'?)
limits: {max_step: 10}
sweep:
  grid: {flow.u_inf: [1.0, 2.0]}
