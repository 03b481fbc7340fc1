# expect: bad_file_missing.yaml:11: key 'fluid.files.0.path': cannot open particle file 'files/no_such_file.csv'
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/no_such_file.csv
run:
  end_time: 1
