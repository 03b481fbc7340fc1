# expect: bad_shape_empty_of.yaml:12: key 'geometry.shapes.0.of': a union needs the names of the shapes it combines (an empty shape)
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
    - name: u
      type: union
