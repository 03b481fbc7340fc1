# expect: bad_obstacle_without_particles.yaml:10: key 'boundary.obstacles': obstacles are made of wall particles
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
boundary:
  obstacles:
    - {lo: [0.6, 0], hi: [0.7, 0.2]}
run: {end_time: 1}
