# expect: bad_file_not_number.yaml:11: key 'fluid.files.0.path': files/not_number.csv:5: column 'y': 'abc' is not a number
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/not_number.csv
run:
  end_time: 1
