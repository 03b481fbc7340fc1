# expect: bad_periodic_name.yaml:6: key 'domain.periodic': value 'w' is not an axis name
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x, w]
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
run: {end_time: 1}
