# expect: 5:13
# message: unknown key 'section.nonlinear.alpha.cubik' (did you mean 'cubic'?)
section:
  nonlinear:
    alpha: {cubik: 1.0}
