# expect: 6:1
# message: a second YAML document | expected one case per file
section:
  chord: 1.0
---
section:
  chord: 2.0
