# A cam-like part given as an SVG path (y as written): a flat base, a round
# nose and a straight flank.
name: svg-cam
units: mm
outline:
  svg: "M 0 0 L 40 0 L 40 10 A 15 15 0 0 1 10 25 L 0 25 Z"
friction:
  mu: 0.3
feeder:
  model: conveyor
  beta_deg: [15, 60]
  belt_width: 120
