# expect: 3:13
# message: flow.rho must be > 0, got 0.0
flow: {rho: 0.0}
