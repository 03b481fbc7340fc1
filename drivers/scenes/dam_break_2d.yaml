# 2D dam break, Martin & Moyce (1952) n^2 = 2: a column a = 0.05715 m (2.25 in) wide and
# 2a = 0.1143 m high released into a dry channel 0.6 m long (refdata/README.md: front
# Z = x/a against T = t sqrt(2 g / a), residual height H = h/(2a) against tau = t sqrt(g/a)).
# Methods as in dam_break_3d.yaml (docs/METHOD.md 4.1.1, 4.7, 2.18, 4.16, 4.12).
# spacing 0.00143 m (a/40 rounded down): 39 x 79 = 3081 particles.
scene:
  name: dam_break_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.6, 0.2]
walls:
  restitution: 0.01
fluid:
  spacing: 0.00143
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # The fastest flow is the surge, about sqrt(2 g 2a) = 1.5 m/s. k = 100 gives a sound speed
  # of 10 m/s (Mach 0.15, density within about 2 % of rho_0) and keeps the sound CFL number
  # sqrt(k) dt / h = 10 * 1e-4 / 0.00286 = 0.35 at dt = 1e-4, like the 3D scene; k = 1000
  # would need dt below 4e-5.
  stiffness: 100
  viscosity: 0.5
  blocks:
    - lo: [0, 0]
      hi: [0.05715, 0.1143]
kernel:
  h_factor: 2.0     # h = 0.00286 m
physics:
  gravity: [0, -9.81]
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 1.0e-4
run:
  # T = t sqrt(2 g / a) = 7.4 at the end: Martin & Moyce's front table stops at T = 3.3
  # (Z = 4.1); the rest of the run shows the surge hitting the far wall at Z = 0.6/a = 10.5.
  end_time: 0.4
output:
  interval: 0.01
