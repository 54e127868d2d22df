# expect: 5:19
# message: motion.pitch.frequency_hz must be >= 0, got -2
motion:
  pitch:
    frequency_hz: -2
