phases:
  - start_s: 10
  - start_s: 5
