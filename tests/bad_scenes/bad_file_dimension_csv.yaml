# expect: bad_file_dimension_csv.yaml:11: key 'fluid.files.0.path': files/z_in_2d.csv:1: a 'z' column, but the scene is 2D
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/z_in_2d.csv
run:
  end_time: 1
