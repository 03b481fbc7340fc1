# expect: bad_shape_wrong_key.yaml:16: key 'geometry.shapes.0.radius': a box shape has no key 'radius' (it reads: lo, hi)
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
      hi: [0.4, 0.4, 0.4]
      radius: 0.3
