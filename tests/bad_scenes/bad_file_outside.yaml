# expect: bad_file_outside.yaml:11: key 'fluid.files.0.path': files/outside.csv:7: point 5 [1.25, 0.05] lies outside the domain
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/outside.csv
run:
  end_time: 1
