# expect: bad_laminar_dt.yaml:10: key 'integrator.dt': the step 0.01 s is above the laminar viscosity's limit 0.125 h^2 / nu
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph, sound_speed: 10, laminar_viscosity: 1.0}
physics: {gravity: [0, -1]}
integrator:
  dt: 0.01
run: {end_time: 1}
