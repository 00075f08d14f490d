controller:
  period: 0.002
