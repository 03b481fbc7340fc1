# expect: bad_shape_of_unknown.yaml:15: key 'geometry.shapes.1.of': no shape is named 'ghost' in geometry.shapes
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
    - {name: ball, type: sphere, radius: 0.1}
    - name: u
      type: intersection
      of: [ball, ghost]
