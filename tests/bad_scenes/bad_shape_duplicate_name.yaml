# expect: bad_shape_duplicate_name.yaml:13: key 'geometry.shapes.1.name': the name 'b' is already that of geometry.shapes.0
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
    - {name: b, type: sphere, radius: 0.1}
    - {name: b, type: sphere, radius: 0.2}
