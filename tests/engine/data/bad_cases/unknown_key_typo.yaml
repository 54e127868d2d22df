# expect: 5:3
# message: unknown key 'section.chrod' (did you mean 'chord'?) | expected one of the keys of 'section': chord, sigma, mu, f_x_hz, f_z_hz, f_alpha_hz, damping, equilibrium
section:
  sigma: 0.1
  chrod: 1.0
