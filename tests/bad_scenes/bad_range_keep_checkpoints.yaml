# expect: bad_range_keep_checkpoints.yaml:15: key 'output.keep_checkpoints': value 0 is below the minimum 1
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
output:
  keep_checkpoints: 0
