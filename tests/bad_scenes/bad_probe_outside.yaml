# expect: bad_probe_outside.yaml:16: key 'probes.list.0.point': [0.5, 1.5] lies outside the domain (component y)
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  rest_density: 1000
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
boundary:
  particles: adami
  obstacles: [{lo: [0.6, 0], hi: [0.7, 0.3]}]
run: {end_time: 1}
probes:
  list:
    - {name: p1, kind: point,
       point: [0.5, 1.5]}
