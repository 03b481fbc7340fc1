# expect: bad_shape_box_inverted.yaml:15: key 'geometry.shapes.0.hi': component y: hi 0.1 is not above lo 0.2 (an empty shape)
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
    - name: b
      type: box
      lo: [0.2, 0.2, 0.2]
      hi: [0.4, 0.1, 0.4]
