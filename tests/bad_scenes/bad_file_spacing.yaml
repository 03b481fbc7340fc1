# expect: bad_file_spacing.yaml:11: key 'fluid.files.0.spacing_tolerance': the particles of files/spacing.csv lie at least 0.2 m from their nearest neighbour (the median), fluid.spacing is 0.1 m
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/spacing.csv
run:
  end_time: 1
