# A block pushed sideways (docs/METHOD.md, "The seed's experiments": "a block pushed sideways by
# a horizontal force"), 2D: a 0.3 m square block rests on the floor at the left of a
# 1.5 m long box; from t = 0.3 s to 0.8 s a horizontal body acceleration of 6 m/s^2 is added
# to gravity (physics.forces), pushing it to the right, where it runs into the far wall.
# 15 x 15 = 225 particles. Methods as in block_into_pool.yaml (docs/METHOD.md 4.1.1, 4.7, 4.16).
scene:
  name: pushed_block
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1.5, 0.6]
walls:
  restitution: 0.01
fluid:
  spacing: 0.02
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # The push gives at most 6 * 0.5 = 3 m/s; sqrt(k) = 20 m/s keeps Mach below 0.15.
  stiffness: 400
  viscosity: 0.5
  blocks:
    - lo: [0.1, 0]
      hi: [0.4, 0.3]
kernel:
  h_factor: 2             # h = 0.04 m
physics:
  xsph: true
  xsph_eps: 0.1
  forces:
    - accel: [6, 0]
      start: 0.3
      stop: 0.8
integrator:
  name: euler
  dt: 5.0e-4              # sound CFL sqrt(k) dt / h = 0.25
run:
  end_time: 2.5
output:
  interval: 0.02
