# A 3-4-5 right triangle.
name: triangle-3-4-5
units: cm
outline:
  polygon: [[0, 0], [4, 0], [0, 3]]
friction:
  mu: 0.3
