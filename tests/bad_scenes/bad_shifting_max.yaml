# expect: scheme.shifting_max
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph, sound_speed: 10, shifting: sun2017, shifting_max: 2}
physics: {gravity: [0, -1]}
integrator: {dt: 1e-3}
run: {end_time: 1}
