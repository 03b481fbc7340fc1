# expect: bad_periodic_axis_2d.yaml:7: key 'domain.periodic': axis z does not exist in 2D
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  # a 2D domain has no z
  periodic: [z]
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
run: {end_time: 1}
