# expect: open_box.stl' is not closed: its edge (1, 1, 1)-(0, 0, 1) belongs to a number of triangles other than two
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
      file: open_box.stl
