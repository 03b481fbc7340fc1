# expect: bad_laminar_internal_energy.yaml:7: key 'scheme.laminar_viscosity': the internal energy (physics.internal_energy) does not take the laminar term's heating
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph, sound_speed: 10, laminar_viscosity: 1.0e-3}
physics: {gravity: [0, -1], internal_energy: true}
integrator: {dt: 1.0e-4}
run: {end_time: 1}
