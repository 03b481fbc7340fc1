# Fluid poured into a cup (docs/METHOD.md, "The seed's experiments": "fluid in a cup"), 2D: two
# slanted wall planes make a trapezoid cup 0.3 m wide at the bottom (the domain floor) that
# widens by 0.5 m per metre of height on each side; a 0.4 m x 0.3 m block falls into it
# and settles about 0.27 m deep. Planes keep the fluid on the side their normal points to
# and use the collision response of (4.12); normals are normalised on load.
# 20 x 15 = 300 particles. Methods as in block_into_pool.yaml (docs/METHOD.md 4.1.1, 4.7, 4.16).
scene:
  name: cup
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 0.8]
walls:
  restitution: 0.01
  planes:
    - point: [0.35, 0]    # left side, from (0.35, 0) up to (0.05, 0.6)
      normal: [2, 1]
      restitution: 0.01
    - point: [0.65, 0]    # right side, from (0.65, 0) up to (0.95, 0.6)
      normal: [-2, 1]
      restitution: 0.01
fluid:
  spacing: 0.02
  rest_density: 1000
  # Free-surface particles lack neighbours and read rho < rho_0; with a stiff k the
  # resulting tension flings them inward at the first step, so p is clamped at 0.
  clamp_negative_pressure: true
  # Falls about 0.2 m: sqrt(2 g 0.2) = 2 m/s; sqrt(k) = 20 m/s is ten times that.
  stiffness: 400
  viscosity: 0.5
  blocks:
    - lo: [0.3, 0.2]
      hi: [0.7, 0.5]
kernel:
  h_factor: 2             # h = 0.04 m
physics:
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 5.0e-4              # sound CFL sqrt(k) dt / h = 0.25
run:
  end_time: 2.0
output:
  interval: 0.02
