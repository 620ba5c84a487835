# The seed paper's block: a 2 x 1 rectangle, centre of mass at its centre.
# Critical friction mu = 0.5 and mu = 2 (docs/mechanics.md, worked example).
name: rectangle-2x1
units: cm
outline:
  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]
friction:
  mu: 0.3
