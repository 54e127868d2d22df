# expect: 6:14
# message: section.nonlinear.alpha.cubic must be finite, got '.nan'
section:
  nonlinear:
    alpha:
      cubic: .nan
