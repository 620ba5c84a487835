# A 40 x 24 plate with a steel insert near one corner: its centre of mass is given.
name: weighted-plate
units: mm
outline:
  polygon: [[0, 0], [40, 0], [40, 24], [0, 24]]
holes:
  - [[28, 6], [34, 6], [34, 12], [28, 12]]
com: [26.0, 9.0]
friction:
  mu: 0.3
