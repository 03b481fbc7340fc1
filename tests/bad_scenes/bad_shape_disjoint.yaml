# expect: bad_shape_disjoint.yaml:14: key 'geometry.shapes.2.of': shape 'both' is empty (the bounds of what it combines do not meet)
scene: {name: bad}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
geometry:
  shapes:
    - {name: a, type: sphere, centre: [0.2, 0.2, 0.2], radius: 0.1}
    - {name: b, type: sphere, centre: [0.7, 0.7, 0.7], radius: 0.1}
    - {name: both, type: intersection, of: [a, b]}
