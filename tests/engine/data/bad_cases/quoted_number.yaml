# expect: 4:10
# message: section.sigma must be a number, got the quoted string '0.1'
section:
  sigma: "0.1"
