# expect: 5:42
# message: unknown key 'tolerence' in flutter | did you mean 'tolerance'? | expected one of the keys speed, tolerance
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 20.0, max: 30.0}, tolerence: 0.01}
