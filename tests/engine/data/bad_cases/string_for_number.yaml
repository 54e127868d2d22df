# expect: 4:8
# message: flow.rho must be a number, got 'heavy'
flow:
  rho: heavy
