# expect: bad_file_behind_plane.yaml:11: key 'fluid.files.0.path': files/behind_plane.csv:2: point 0 [0.05, 0.05] lies behind wall plane walls.planes.0
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/behind_plane.csv
run:
  end_time: 1
walls:
  planes:
    - point: [0, 0.2]
      normal: [0, 1]
