# expect: bad_shape_cycle.yaml:12: key 'geometry.shapes.0.of': shape 'a' contains itself through its 'of' names (a cycle)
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
    - {name: a, type: union, of: [b]}
    - {name: b, type: difference, of: [c, a]}
    - {name: c, type: sphere, centre: [0.2, 0.2, 0.2], radius: 0.1}
