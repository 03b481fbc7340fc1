# expect: bad_shifting_graphics.yaml:7: key 'scheme.shifting': needs scheme.name: wcsph
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: graphics, shifting: sun2017}
physics: {gravity: [0, -1]}
integrator: {dt: 1e-3}
run: {end_time: 1}
