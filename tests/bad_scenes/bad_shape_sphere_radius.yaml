# expect: bad_shape_sphere_radius.yaml:12: key 'geometry.shapes.0.radius': a sphere needs a radius above 0 (an empty shape)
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
    - name: ball
      type: sphere
      centre: [0.2, 0.2, 0.2]
