# A block dropped into a pool (docs/METHOD.md, "The seed's experiments": "a block dropped into a
# pool"), 2D: a layer 0.2 m deep covers the floor of a 1 m x 1 m box and a 0.2 m square
# block falls 0.3 m into it. Methods: poly6 density, spiky pressure, viscosity kernel
# (4.1.1), p = k (rho - rho_0) (4.7), XSPH (2.18), semi-implicit Euler (4.16, 4.17).
# 50 x 10 + 10 x 10 = 600 particles: runs in seconds.
scene:
  name: block_into_pool
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
walls:
  restitution: 0.01
fluid:
  spacing: 0.02
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # The block hits the pool at about sqrt(2 g 0.3) = 2.4 m/s; sqrt(k) = 24.5 m/s is ten
  # times that (density within about 1 % of rho_0).
  stiffness: 600
  viscosity: 0.5
  blocks:
    - lo: [0, 0]          # the pool
      hi: [1, 0.2]
    - lo: [0.4, 0.5]      # the falling block
      hi: [0.6, 0.7]
kernel:
  h_factor: 2             # h = 0.04 m
physics:
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 5.0e-4              # sound CFL sqrt(k) dt / h = 0.31
run:
  end_time: 1.5
output:
  interval: 0.02
