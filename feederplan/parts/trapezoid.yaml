name: trapezoid
units: mm
outline:
  polygon: [[0, 0], [40, 0], [30, 15], [8, 15]]
friction:
  mu: 0.3
