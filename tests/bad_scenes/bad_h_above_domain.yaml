# expect: bad_h_above_domain.yaml:12: key 'kernel.h': the kernel support 0.6 m (h = 0.6 m) exceeds the domain's largest extent 0.5 m
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [0.5, 0.5, 0.5]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0, 0], hi: [0.5, 0.5, 0.5]}
kernel:
  h: 0.6
run:
  end_time: 1
