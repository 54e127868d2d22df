# expect: 6:14
# message: section.nonlinear.z.cubic must be a number, got 'stiff'
section:
  nonlinear:
    z:
      cubic: stiff
