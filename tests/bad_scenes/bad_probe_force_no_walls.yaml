# expect: bad_probe_force_no_walls.yaml:10: key 'probes.list.0.obstacle': a force probe sums over the obstacle's wall particles: set boundary.particles to dynamic or adami
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
run: {end_time: 1}
probes:
  list:
    - {name: f, kind: force}
