# expect: bad_shape_stl_no_file.yaml:12: key 'geometry.shapes.0.file': an stl shape needs a file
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
    - name: m
      type: stl
