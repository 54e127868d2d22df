# expect: 5:48
# message: flutter.scan must be >= 2, got 1 | expected an integer >= 2
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 20.0, max: 30.0}, scan: 1}
