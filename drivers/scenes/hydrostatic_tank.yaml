# 2D hydrostatic tank (refdata/README.md, after Adami et al. 2012): a tank 2 x 1 with water
# at rest to depth H = 0.9, g = 1, rho_0 = 1000, spacing 0.02; the exact pressure is
# p = rho_0 g (H - z). Run with the graphics scheme (docs/METHOD.md 4.1.1, 4.7, 4.16, 4.12):
# summation density with the Müller kernels, p = k (rho - rho_0), walls by geometric
# collision only (no boundary particles), so particles within a support of a wall or the
# surface read a low density. bench/validation/hydrostatic.py compares the settled profile.
# 100 x 45 = 4500 particles, 15 000 steps, about 15 s on one core.
scene:
  name: hydrostatic_tank
  dimension: 2
domain:
  lo: [0, 0]
  hi: [2, 1]
walls:
  restitution: 0.01
  open_top: true
fluid:
  spacing: 0.02
  rest_density: 1000
  # c_0 = 10 sqrt(g H) = 9.49, k = c_0^2 = 90: density within about 1 % of rho_0.
  stiffness: 90
  # Free-surface and wall particles read rho < rho_0; without the clamp their tension pulls
  # the surface layer inward. The clamp keeps p >= 0, as in the dam-break scenes.
  clamp_negative_pressure: true
  # Gravity is switched on at t = 0 (no ramp). nu = mu / rho_0 = 0.5 m^2/s damps the
  # start-up sloshing and sound: the kinetic energy is 1e-4 of its peak at t = 6. Its
  # step limit 0.125 h^2 rho_0 / mu = 4.0e-4 s sets dt.
  viscosity: 500
  blocks:
    - lo: [0, 0]
      hi: [2, 0.9]
kernel:
  h_factor: 2.0     # h = 0.04 (Müller kernels: support h)
physics:
  gravity: [0, -1]
integrator:
  name: euler
  # Sound CFL: c_0 dt / h = 9.49 * 4e-4 / 0.04 = 0.095; the viscous limit is 4.0e-4.
  dt: 4.0e-4
run:
  end_time: 6.0
output:
  interval: 0.5
