# expect: 4:1
# message: starts 12 deg from alpha_e, at or beyond flutter.max_alpha_deg = 10 deg | expected a small initial perturbation
base: {motion: {type: aeroelastic, initial: {alpha_deg: 12.0}}}
flutter: {speed: {min: 20.0, max: 30.0}}
