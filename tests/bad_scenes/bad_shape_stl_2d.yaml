# expect: bad_shape_stl_2d.yaml:13: key 'geometry.shapes.0.type': an STL mesh is a 3D shape (give a 3D scene)
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0]
      hi: [0.5, 0.5]
geometry:
  shapes:
    - name: m
      type: stl
      file: open_box.stl
