# expect: 5:1
# message: the flutter block has no speed range | expected speed: {min: U_MIN, max: U_MAX}
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {tolerance: 0.01}
