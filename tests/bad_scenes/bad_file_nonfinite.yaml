# expect: bad_file_nonfinite.yaml:11: key 'fluid.files.0.path': files/nonfinite.csv:4: column 'y': inf is not finite
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/nonfinite.csv
run:
  end_time: 1
