# expect: bad_clamp_region_without_clamp.yaml:6: key 'fluid.clamp_region': needs fluid.clamp_negative_pressure: true
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  clamp_region: surface
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
physics: {gravity: [0, -1]}
integrator: {name: euler, dt: 1e-4}
run: {end_time: 1}
