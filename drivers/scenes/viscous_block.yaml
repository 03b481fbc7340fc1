# A very viscous ("chocolate") block (docs/METHOD.md, "The seed's experiments"; the seed's
# Fig. 4.7 shows a viscous mass falling on a table), 2D: a 0.2 m x 0.3 m block with
# mu = 20 Pa s (melted chocolate is of that order) drops 0.25 m and spreads slowly. The
# internal energy (4.8, 4.9) is on: the viscous dissipation shows up as heating.
# 20 x 30 = 600 particles. Methods as in block_into_pool.yaml (docs/METHOD.md 4.1.1, 4.7, 4.16).
scene:
  name: viscous_block
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 0.6]
walls:
  restitution: 0.01
fluid:
  spacing: 0.01
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  stiffness: 400          # sqrt(k) = 20 m/s, ten times the impact speed sqrt(2 g 0.25)
  viscosity: 20
  blocks:
    - lo: [0.1, 0.25]
      hi: [0.3, 0.55]
kernel:
  h_factor: 2             # h = 0.02 m
physics:
  internal_energy: true
integrator:
  name: euler
  # Sound CFL sqrt(k) dt / h = 0.3; the viscous limit 0.125 h^2 rho_0 / mu = 2.5e-3 s is
  # far above it.
  dt: 3.0e-4
run:
  end_time: 2.0
output:
  interval: 0.02
