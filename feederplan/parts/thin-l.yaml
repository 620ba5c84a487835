# A thin L, arms 10 x 1: its centre of mass lies far from its hull's centroid.
name: thin-l
units: mm
outline:
  polygon: [[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]]
friction:
  mu: 0.3
