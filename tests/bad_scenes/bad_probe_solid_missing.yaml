# expect: bad_probe_solid_missing.yaml:24: key 'probes.list.0.solid': solid 1 does not exist (boundary.solids has 1)
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
geometry:
  shapes:
    - {name: disc, type: sphere, centre: [0.5, 0.3], radius: 0.1}
boundary:
  particles: adami
  solids:
    - shape: disc
fluid:
  spacing: 0.05
  rest_density: 1000
  blocks:
    - {lo: [0, 0], hi: [1, 0.6]}
scheme: {name: wcsph}
run:
  end_time: 1
probes:
  list:
    - {name: f, kind: force,
       solid: 1}
