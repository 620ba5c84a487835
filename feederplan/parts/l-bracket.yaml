# A concave L-bracket: planned on its convex hull with its true centre of mass.
name: l-bracket
units: mm
outline:
  polygon: [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]]
friction:
  mu: 0.3
feeder:
  model: push
  delta_deg: [5, 175]
