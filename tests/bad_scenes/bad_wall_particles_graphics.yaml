# expect: bad_wall_particles_graphics.yaml:8: key 'boundary.particles': boundary particles need scheme.name: wcsph
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
boundary:
  particles: adami
run: {end_time: 1}
