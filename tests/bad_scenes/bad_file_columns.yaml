# expect: bad_file_columns.yaml:11: key 'fluid.files.0.path': files/columns.csv:6: 3 values, the header names 4 columns
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/columns.csv
run:
  end_time: 1
