# 2D Poiseuille flow after Morris, Fox & Zhu (1997): a channel of height L = 0.1 m between
# two plates (Adami wall particles below y = 0 and above y = L, no-slip through their
# extrapolated velocity), periodic in x, the fluid at rest at t = 0 and driven by a body
# force F along x. nu = 1e-3 m^2/s (Morris' laminar viscosity, scheme.laminar_viscosity)
# and F = 8e-3 m/s^2 give the steady centre velocity u_max = F L^2 / (8 nu) = 0.01 m/s and
# Re = u_max L / nu = 1. bench/validation/poiseuille.py compares the transient and steady
# profiles with the series solution. 20 x 40 = 800 fluid particles.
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
  sound_speed: 0.1           # 10 u_max: density variations of 1 %
  laminar_viscosity: 1.0e-3
  artificial_viscosity: 0    # the laminar term alone
  density: continuity
  delta: 0.1
boundary:
  particles: adami
kernel:
  h_factor: 1.5
integrator:
  name: euler
  # The viscous limit 0.125 h^2 / nu = 1.76e-3 s (h = 3.75e-3 m); acoustic c_0 dt / h = 0.04.
  dt: 1.5e-3
run:
  # The slowest transient decays as exp(-pi^2 nu t / L^2): 1e-3 of it is left at t = 7 s.
  end_time: 7.0
output:
  interval: 0.25
