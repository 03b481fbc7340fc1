# expect: bad_obstacle_outside.yaml:10: key 'boundary.obstacles.0.hi': component y: hi 1.5 lies outside the domain
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
boundary:
  particles: adami
  obstacles: [{lo: [0.6, 0], hi: [0.7, 1.5]}]
run: {end_time: 1}
