# expect: bad_file_dimension_hdf5.yaml:11: key 'fluid.files.0.path': files/dim3.h5: dataset position is 4 x 3, the scene is 2D (dimension mismatch)
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/dim3.h5
run:
  end_time: 1
