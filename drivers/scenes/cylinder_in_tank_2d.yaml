# A submerged cylinder (a disc in 2D) at rest in a tank of water at rest, with the
# weakly-compressible scheme and Adami wall particles: the tank's walls and the disc's
# (boundary.solids: wall particles on the lattice inside the disc, within the wall-layer
# depth of its surface). Nothing should move: the test of a solid's wall particles is that
# the water stays at rest around it with the hydrostatic pressure. Tank 0.4 m x 0.3 m,
# water 0.25 m deep (80 x 50 lattice points at 0.005 m less the 316 inside the disc of
# radius 0.05 m centred 0.12 m above the floor). Probes: the fluid's force on the disc
# (Archimedes: rho g pi r^2 = 77.05 N per metre of depth, upwards) and the pressure at the
# floor beside it (rho g 0.25 m = 2452.5 Pa), every 0.005 s into cylinder_in_tank_2d_probes.csv.
scene:
  name: cylinder_in_tank_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.4, 0.3]
walls:
  restitution: 0.01
geometry:
  shapes:
    - name: disc
      type: sphere
      centre: [0.2, 0.12]
      radius: 0.05
boundary:
  particles: adami
  solids:
    - shape: disc
fluid:
  spacing: 0.005
  rest_density: 1000
  blocks:
    - lo: [0, 0]
      hi: [0.4, 0.25]
scheme:
  name: wcsph
  kernel: wendland_c2
  artificial_viscosity: 0.1
  density: continuity
  delta: 0.1
  hydrostatic_start: true
kernel:
  h_factor: 1.3
physics:
  gravity: [0, -9.81]
integrator:
  name: euler
  adaptive: true
  cfl: 0.2
  dt: 1.0e-4
run:
  end_time: 0.2
output:
  interval: 0.02
probes:
  interval: 0.005
  list:
    - {name: disc, kind: force, solid: 0, point: [0.2, 0.12]}
    - {name: floor, kind: point, point: [0.05, 0.0025]}
