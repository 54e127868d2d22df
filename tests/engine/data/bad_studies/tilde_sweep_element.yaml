# expect: 7:9
# message: value 1 of 'flow.u_inf' is empty | expected a value for every element of the list
sweep:
  zip:
    flow.u_inf:
      - 5.0
      - ~
      -
    section.mu: [0.05, 0.1, 0.2]
