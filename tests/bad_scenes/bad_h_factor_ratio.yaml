# expect: bad_h_factor_ratio.yaml:12: key 'kernel.h_factor': h = 0.9 m is 9 times fluid.spacing 0.1 m; the limit is 8
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0, 0], hi: [0.5, 0.5, 0.5]}
kernel:
  h_factor: 9
run:
  end_time: 1
