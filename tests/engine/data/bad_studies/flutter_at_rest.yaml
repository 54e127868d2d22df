# expect: 7:1
# message: starts at rest at its equilibrium | case #1 of the sweep: section.mu = 0.08 | expected a small perturbation in base.motion.initial
base:
  motion: {type: aeroelastic}
sweep:
  zip: {section.mu: [0.05, 0.08], motion.initial.alpha_deg: [0.5, 0.0]}
flutter: {speed: {min: 20.0, max: 30.0}}
