# expect: bad_periodic_block_spacing.yaml:11: key 'fluid.blocks.0.hi': the block spans periodic axis x, whose period 1 m is not a whole number of spacings 0.3 m
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x]
fluid:
  spacing: 0.3
  blocks:
    - lo: [0, 0]
      hi: [1, 0.6]
kernel: {h_factor: 1.2}
run: {end_time: 1}
