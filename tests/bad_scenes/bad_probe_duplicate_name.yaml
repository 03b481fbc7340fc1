# expect: bad_probe_duplicate_name.yaml:16: key 'probes.list.1.name': the name 'p1' is taken by probes.list.0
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
    - {name: p1, kind: point, point: [0.5, 0.5]}
    - {name: p1, kind: gauge, point: [0.2, 0], end: [0.2, 1]}
