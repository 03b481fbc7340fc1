# 2D open channel with a velocity inlet and an outlet: water enters through the left face
# (x = 0, 0 <= y <= 0.05 m) at 0.5 m/s, runs along the floor of a 0.6 m channel and leaves
# through its right face. The inlet lets in one lattice layer every spacing / 0.5 s (5
# particles a layer at spacing 0.01: 250 particles/s, 0.125 kg/s of water per metre of
# depth); the outlet removes what crosses x = 0.6 m; the energy log's inflow_mass and
# outflow_mass columns (kg a step) carry the budget. Weakly-compressible scheme, Adami walls
# on the floor and the left face (the top is open, the right face is the outlet).
scene:
  name: channel_inflow_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.6, 0.2]
walls:
  open_top: true
fluid:
  spacing: 0.01
  rest_density: 1000
boundary:
  particles: adami
  inlets:
    - lo: [0, 0]
      hi: [0, 0.05]
      velocity: [0.5, 0]
  outlets:
    - face: x+
scheme:
  name: wcsph
  kernel: wendland_c2
  artificial_viscosity: 0.1
  density: continuity
  delta: 0.1
kernel:
  h_factor: 1.3
physics:
  gravity: [0, -9.81]
integrator:
  name: euler
  adaptive: true
  cfl: 0.2
  dt: 1.0e-3
run:
  end_time: 3.0
output:
  interval: 0.05
