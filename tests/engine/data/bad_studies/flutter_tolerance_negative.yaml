# expect: 5:53
# message: flutter.tolerance must be in (0, 0.5], got -0.01 | expected a relative tolerance
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 20.0, max: 30.0}, tolerance: -0.01}
