# 2D Poiseuille flow after Morris, Fox & Zhu (1997): a channel of height L = 0.1 m between
# two plates (Adami wall particles below y = 0 and above y = L), periodic in x, the fluid
# at rest at t = 0 and driven by a body force F along x. nu = 1e-3 m^2/s and F = 8e-3 m/s^2
# give the steady centre velocity u_max = F L^2 / (8 nu) = 0.01 m/s and Re = u_max L / nu
# = 1. The weakly-compressible scheme's viscosity is Monaghan's (nu = alpha c_0 h / 8 in
# 2D, docs/METHOD.md), so alpha = 8 nu / (c_0 h). bench/validation/poiseuille.py compares
# the transient and steady profiles with the series solution. 20 x 40 = 800 fluid particles.
scene:
  name: poiseuille_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.05, 0.1]
  periodic: [x]
fluid:
  spacing: 0.0025
  rest_density: 1000
  blocks:
    - lo: [0, 0]
      hi: [0.05, 0.1]
physics:
  gravity: [0, 0]
  forces:
    - accel: [8.0e-3, 0]
      start: 0
      stop: 1.0e9
scheme:
  name: wcsph
  kernel: wendland_c2
  sound_speed: 1.0667        # 8 nu / (alpha h): Mach 0.01
  # nu = alpha c_0 h / 8 = 1e-3 m^2/s with h = 0.00375 m (alpha at its limit 2)
  artificial_viscosity: 2
  density: continuity
  delta: 0.1
boundary:
  particles: adami
kernel:
  h_factor: 1.5
integrator:
  name: euler
  # Acoustic CFL c_0 dt / h = 0.17; the viscous limit 0.125 h^2 / nu = 1.8e-3 s.
  dt: 6.0e-4
run:
  end_time: 7.0
output:
  interval: 0.5
