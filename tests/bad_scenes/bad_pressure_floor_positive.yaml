# expect: bad_pressure_floor_positive.yaml:7: key 'fluid.pressure_floor': value 500 is above the maximum 0
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  clamp_negative_pressure: true
  pressure_floor: 500
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
physics: {gravity: [0, -1]}
integrator: {name: euler, dt: 1e-4}
run: {end_time: 1}
