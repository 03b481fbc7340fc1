# expect: bad_file_no_position.yaml:11: key 'fluid.files.0.path': files/no_position.h5: no dataset position (N x 2) at the root
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/no_position.h5
run:
  end_time: 1
