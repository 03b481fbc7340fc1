# expect: bad_file_unknown_column.yaml:11: key 'fluid.files.0.path': files/unknown_column.csv:1: header column 3 'pressure' is none of
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/unknown_column.csv
run:
  end_time: 1
