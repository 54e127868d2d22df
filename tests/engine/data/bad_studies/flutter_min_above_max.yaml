# expect: 5:35
# message: flutter.speed.max (20.0) must exceed flutter.speed.min (30.0) | expected min < max
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 30.0, max: 20.0}}
