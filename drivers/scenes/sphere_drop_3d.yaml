# A sphere of water (radius 0.1 m) dropped from 0.18 m above a pool 0.12 m deep, with the
# seed's graphics scheme (as dam_break_3d.yaml). The sphere is a fluid block whose lattice
# is cut by a shape (fluid.blocks.N.shape, geometry.shapes): only the points of its box
# inside the sphere are filled. Pool 30 x 30 x 6 = 5400 particles, sphere 504; the sphere
# falls at 1 m/s at the start and meets the pool at about t = 0.17 s.
scene:
  name: sphere_drop_3d
  dimension: 3
domain:
  lo: [0, 0, 0]
  hi: [0.6, 0.6, 0.7]
walls:
  restitution: 0.01
geometry:
  shapes:
    - name: drop
      type: sphere
      centre: [0.3, 0.3, 0.4]
      radius: 0.1
fluid:
  spacing: 0.02
  rest_density: 1000
  clamp_negative_pressure: true
  stiffness: 1000
  viscosity: 0.5
  blocks:
    - lo: [0, 0, 0]
      hi: [0.6, 0.6, 0.12]
    - lo: [0.19, 0.19, 0.29]
      hi: [0.41, 0.41, 0.51]
      shape: drop
      velocity: [0, 0, -1]
kernel:
  h_factor: 2.0
physics:
  gravity: [0, 0, -9.81]
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 4.0e-4
run:
  end_time: 0.5
output:
  interval: 0.02
