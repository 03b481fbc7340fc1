# A tank filled by a source of particles (docs/METHOD.md, "The seed's experiments": "a tank
# filled by a source"), 2D: an emitter near the top left of an empty 0.6 m x 0.6 m tank
# releases particles moving right at 0.5 m/s, 300 per second for 1.5 s (450 particles,
# about 0.18 m^2 of water, a layer 0.3 m deep), then the water settles.
# Methods as in block_into_pool.yaml (docs/METHOD.md 4.1.1, 4.7, 2.18, 4.16).
scene:
  name: tank_fill
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.6, 0.6]
walls:
  restitution: 0.01
fluid:
  spacing: 0.02
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # The stream lands at about sqrt(2 g 0.46) = 3 m/s; sqrt(k) = 30 m/s is ten times that.
  stiffness: 900
  viscosity: 0.5
  emitters:
    - lo: [0.04, 0.44]
      hi: [0.14, 0.48]
      velocity: [0.5, 0]
      rate: 300
      start: 0
      stop: 1.5
kernel:
  h_factor: 2             # h = 0.04 m
physics:
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 4.0e-4              # sound CFL sqrt(k) dt / h = 0.3
run:
  end_time: 2.5
output:
  interval: 0.05
