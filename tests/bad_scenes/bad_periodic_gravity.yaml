# expect: bad_periodic_gravity.yaml:10: key 'physics.gravity': has a component along periodic axis y
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [y]
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 1]}]
physics: {gravity: [0, -9.81]}
run: {end_time: 1}
