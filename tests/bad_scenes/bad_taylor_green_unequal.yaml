# expect: bad_taylor_green_unequal.yaml:9: key 'fluid.initial_velocity': taylor_green needs equal x and y periods, the domain's are 1 m and 0.5 m
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 0.5]
  periodic: [x, y]
fluid:
  spacing: 0.1
  initial_velocity: taylor_green
  initial_amplitude: 1
  blocks: [{lo: [0, 0], hi: [1, 0.5]}]
physics: {gravity: [0, 0]}
run: {end_time: 1}
