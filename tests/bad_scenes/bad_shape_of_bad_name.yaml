# expect: bad_shape_of_bad_name.yaml:14: key 'geometry.shapes.0.of': value 'a b' is not a shape name (letters, digits, '_' and '-', at most 31)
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
      of: [ball, "a b"]
