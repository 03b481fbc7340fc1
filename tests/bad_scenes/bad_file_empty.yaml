# expect: bad_file_empty.yaml:11: key 'fluid.files.0.path': files/empty.csv: the file is empty
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/empty.csv
run:
  end_time: 1
