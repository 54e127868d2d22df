# expect: 5:1
# message: a flutter search needs an aeroelastic case | got motion.type prescribed | expected base with motion.type: aeroelastic
base:
  motion: {type: prescribed, initial: {alpha_deg: 0.5}}
flutter: {speed: {min: 20.0, max: 30.0}}
