# expect: 3:1
# message: dotted key 'section.chord' in a case file | expected nested maps
section.chord: 1.0
