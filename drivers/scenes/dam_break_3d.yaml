# 3D dam break: the built-in default scene (`sph run` with no file).
# A water column of width a = 0.3 m and height 2a = 0.6 m (Martin & Moyce's n^2 = 2 case,
# see bench/validation/refdata/README.md: front Z = x/a against T = t sqrt(2 g / a)) collapses
# into a dry channel 1.6 m long. x runs along the channel, y across it, z up; gravity -z.
# Methods (docs/METHOD.md): density by summation with poly6, pressure p = k (rho - rho_0) (4.7)
# with the spiky gradient, viscosity with the viscosity-kernel laplacian (4.1.1), XSPH (2.18),
# semi-implicit Euler (4.16, 4.17), put-back walls with restitution lambda (4.12).
# 21 x 28 x 42 = 24696 particles; about a minute on 2 cores.
scene:
  name: dam_break_3d
  dimension: 3
domain:
  lo: [0, 0, 0]
  hi: [1.6, 0.4, 0.8]
walls:
  box: true
  restitution: 0.01
fluid:
  spacing: 0.014
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # sqrt(k) = 31.6 m/s is about 9 times the fastest surge, sqrt(2 g 0.6) = 3.4 m/s, so the
  # density stays within about 1 % of rho_0.
  stiffness: 1000
  viscosity: 0.5
  blocks:
    - lo: [0, 0, 0]
      hi: [0.3, 0.4, 0.6]
kernel:
  h_factor: 2.0     # h = 0.028 m, about 33 neighbours
  density: poly6
  pressure: spiky
  viscosity: viscosity
physics:
  gravity: [0, 0, -9.81]
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  # sound CFL: sqrt(k) dt / h = 31.6 * 2.8e-4 / 0.028 = 0.32
  dt: 2.8e-4
run:
  end_time: 1.0
output:
  interval: 0.05
