# expect: bad_taylor_green_not_periodic.yaml:9: key 'fluid.initial_velocity': taylor_green needs a domain periodic in x and y
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x]
fluid:
  spacing: 0.1
  initial_velocity: taylor_green
  initial_amplitude: 1
  blocks: [{lo: [0, 0], hi: [1, 1]}]
run: {end_time: 1}
