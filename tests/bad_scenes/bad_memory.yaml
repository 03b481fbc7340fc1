# expect: bad_memory.yaml:8: key 'fluid.spacing': the run needs at least
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1.6, 1.6, 1.6]
fluid:
  spacing: 0.001
  blocks:
    - {lo: [0, 0, 0], hi: [1.58, 1.58, 1.58]}
kernel:
  h_factor: 8
run:
  end_time: 1
