# expect: bad_file_header_only.yaml:11: key 'fluid.files.0.path': files/header_only.csv:1: no particle rows after the header (an empty file)
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/header_only.csv
run:
  end_time: 1
