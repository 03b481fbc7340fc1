# expect: bad_file_nan_velocity.yaml:11: key 'fluid.files.0.path': files/nan_velocity.h5: dataset velocity row 2 holds nan (not finite)
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/nan_velocity.h5
run:
  end_time: 1
