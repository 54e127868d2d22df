# expect: 5:10
# message: flutter must be a map, got '25.0' | expected {speed: {min: U_MIN, max: U_MAX}
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: 25.0
