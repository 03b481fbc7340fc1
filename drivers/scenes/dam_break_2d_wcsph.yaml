# 2D dam break, Martin & Moyce (1952) n^2 = 2, with the weakly-compressible scheme: the
# column of dam_break_2d.yaml (a = 0.05715 m wide, 2a high, in a channel 0.6 m long) with the
# Tait EOS, Wendland C2 kernel, continuity density with delta-SPH, Monaghan artificial
# viscosity and Adami wall particles (scheme.*, boundary.*; drivers/scenes/README.md).
# spacing 0.00143 m (a/40, H/dx = 80): 39 x 79 = 3081 fluid particles and 3 layers of walls.
scene:
  name: dam_break_2d_wcsph
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.6, 0.2]
walls:
  restitution: 0.01
fluid:
  spacing: 0.00143
  rest_density: 1000
  blocks:
    - lo: [0, 0]
      hi: [0.05715, 0.1143]
scheme:
  name: wcsph
  kernel: wendland_c2
  # 0 = 10 x sqrt(2 g 2a) = 15.0 m/s: Mach 0.1 at the surge, density within 1 %.
  sound_speed: 0
  # alpha = 0.1: with 0.02 the thin surge tip runs 0.2 in Z ahead of the measured front at
  # a/40 (front RMS 0.22); 0.1 damps it (0.095). Martin & Moyce's gate and floor slow their
  # front; the model has neither.
  artificial_viscosity: 0.1
  density: continuity
  delta: 0.1
  hydrostatic_start: true
boundary:
  particles: adami
kernel:
  h_factor: 1.3     # h = 0.00186 m, support 2h = 2.6 spacings
physics:
  gravity: [0, -9.81]
integrator:
  name: euler
  # CFL-limited: dt = 0.2 min(h / (c_0 + |v|max), sqrt(h / |a|max)), about 2.4e-5 s.
  adaptive: true
  cfl: 0.2
  dt: 1.0e-4
run:
  end_time: 0.4
output:
  interval: 0.01
