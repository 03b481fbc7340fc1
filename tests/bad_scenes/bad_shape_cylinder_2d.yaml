# expect: bad_shape_cylinder_2d.yaml:13: key 'geometry.shapes.0.type': a cylinder is a 3D shape; in 2D a disc is a sphere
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
    - name: c
      type: cylinder
      axis: [0, 1]
      radius: 0.1
      length: 0.3
