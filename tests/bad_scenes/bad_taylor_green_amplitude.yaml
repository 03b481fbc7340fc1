# expect: bad_taylor_green_amplitude.yaml:1: key 'fluid.initial_amplitude': fluid.initial_velocity taylor_green needs an amplitude above 0
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x, y]
fluid:
  spacing: 0.1
  initial_velocity: taylor_green
  blocks: [{lo: [0, 0], hi: [1, 1]}]
physics: {gravity: [0, 0]}
run: {end_time: 1}
