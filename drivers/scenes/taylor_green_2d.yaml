# 2D Taylor-Green vortex (Taylor & Green 1937; the SPH test of Adami, Hu & Adams 2013):
# a unit box periodic in x and y, u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x)
# cos(2 pi y), U = 1 m/s, Re = U L / nu = 100 with Morris' laminar viscosity
# (scheme.laminar_viscosity) and no artificial one. The velocity decays as
# exp(-8 pi^2 nu t / L^2) (the kinetic energy at twice the rate);
# bench/validation/taylor_green.py compares. 50 x 50 = 2500 particles. Particle shifting
# (delta+, coefficient 3) keeps the lattice ordered: without it the decay runs 1.7 to 3
# times too fast once the particles disorder (docs/RESULTS.md).
scene:
  name: taylor_green_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x, y]
fluid:
  spacing: 0.02
  rest_density: 1000
  initial_velocity: taylor_green
  initial_amplitude: 1.0
  blocks:
    - lo: [0, 0]
      hi: [1, 1]
physics:
  gravity: [0, 0]
scheme:
  name: wcsph
  kernel: wendland_c2
  sound_speed: 10            # 10 U: density variations of 1 %
  laminar_viscosity: 0.01     # Re = 100
  artificial_viscosity: 0
  density: continuity
  delta: 0.1
  shifting: sun2017
  shifting_coefficient: 3
kernel:
  h_factor: 1.5
integrator:
  name: euler
  # Acoustic CFL: c_0 dt / h = 10 * 5e-4 / 0.03 = 0.17; the viscous limit 0.125 h^2 / nu
  # is 0.011 s.
  dt: 5.0e-4
run:
  end_time: 1.0
output:
  interval: 0.1
