# The seed paper's curved part (its figures 5, 6, 9-12): a rounded rectangle.
name: rounded-rectangle
units: mm
outline:
  path:
    - line: [[10, 0], [50, 0]]
    - arc: {center: [50, 10], radius: 10, start_deg: -90, end_deg: 0}
    - line: [[60, 10], [60, 20]]
    - arc: {center: [50, 20], radius: 10, start_deg: 0, end_deg: 90}
    - line: [[50, 30], [10, 30]]
    - arc: {center: [10, 20], radius: 10, start_deg: 90, end_deg: 180}
    - line: [[0, 20], [0, 10]]
    - arc: {center: [10, 10], radius: 10, start_deg: 180, end_deg: 270}
friction:
  mu: 0.3
