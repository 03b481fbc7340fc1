# expect: bad_h_ratio.yaml:12: key 'kernel.h': h = 1 m is 10 times fluid.spacing 0.1 m; the limit is 8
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
  h: 1.0
run:
  end_time: 1
