# expect: bad_periodic_short.yaml:6: key 'domain.periodic': the period along x, 0.15 m, is shorter than 2 kernel supports
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [0.15, 1]
  periodic: [x]
fluid:
  # h = support = 0.1 (the graphics kernels): the period holds 1.5 supports
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.15, 0.5]}]
run: {end_time: 1}
