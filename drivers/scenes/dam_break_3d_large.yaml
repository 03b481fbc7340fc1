# 3D dam break at a finer lattice for the throughput benchmark (bench/): the geometry and
# methods of dam_break_3d.yaml (Martin & Moyce n^2 = 2 column, docs/METHOD.md 4.1.1, 4.7, 4.16),
# spacing 0.008 m, so the column holds about 37 x 50 x 75 = 139 000 particles.
# The run is short: a benchmark measures particle-steps per second, not the flow.
scene:
  name: dam_break_3d_large
  dimension: 3
domain:
  lo: [0, 0, 0]
  hi: [1.6, 0.4, 0.8]
walls:
  restitution: 0.01
fluid:
  spacing: 0.008
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  stiffness: 1000
  viscosity: 0.5
  blocks:
    - lo: [0, 0, 0]
      hi: [0.3, 0.4, 0.6]
kernel:
  h_factor: 2.0     # h = 0.016 m
physics:
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  # sound CFL: sqrt(k) dt / h = 31.6 * 1.6e-4 / 0.016 = 0.32, as in dam_break_3d
  dt: 1.6e-4
run:
  end_time: 0.016   # 100 steps
output:
  interval: 0       # only the final snapshot
  fields: [position, velocity, density, pressure]
