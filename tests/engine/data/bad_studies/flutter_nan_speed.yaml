# expect: 5:35
# message: flutter.speed.max must be finite, got '.nan' | expected a finite number
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 20.0, max: .nan}}
