# expect: bad_shape_cylinder_axis.yaml:12: key 'geometry.shapes.0.axis': the axis has zero length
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
    - name: c
      type: cylinder
      centre: [0.5, 0.5, 0.5]
      radius: 0.1
      length: 0.3
