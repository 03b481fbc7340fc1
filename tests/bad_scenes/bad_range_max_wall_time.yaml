# expect: bad_range_max_wall_time.yaml:14: key 'run.max_wall_time': value -60 is below the minimum 0
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
run:
  end_time: 1
  max_wall_time: -60
