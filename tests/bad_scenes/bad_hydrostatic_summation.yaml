# expect: bad_hydrostatic_summation.yaml:10: key 'scheme.hydrostatic_start': needs scheme.name: wcsph with scheme.density: continuity
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme:
  name: wcsph
  density: summation
  hydrostatic_start: true
run: {end_time: 1}
