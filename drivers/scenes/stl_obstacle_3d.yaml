# A 3D dam break onto an obstacle read from an STL file: the column of dam_break_3d.yaml
# (0.3 m wide, 0.6 m high, the channel 1.6 m long) at spacing 0.025 m (12 x 16 x 24 = 4608
# particles) runs into a square pillar turned edge-on to the flow (obstacle.stl beside this
# file, written by make_obstacle_stl.py: 0.12 m wide, 0.2 m high, at x = 0.9 m). The pillar
# is a solid (boundary.solids): particles that enter it are put back on its nearest surface
# point and their velocity reflected about its normal with restitution 0.01. The front
# reaches the pillar at about t = 0.25 s.
scene:
  name: stl_obstacle_3d
  dimension: 3
domain:
  lo: [0, 0, 0]
  hi: [1.6, 0.4, 0.8]
walls:
  restitution: 0.01
geometry:
  shapes:
    - name: pillar
      type: stl
      file: obstacle.stl
boundary:
  solids:
    - shape: pillar
      restitution: 0.01
fluid:
  spacing: 0.025
  rest_density: 1000
  clamp_negative_pressure: true
  stiffness: 1000
  viscosity: 0.5
  blocks:
    - lo: [0, 0, 0]
      hi: [0.3, 0.4, 0.6]
kernel:
  h_factor: 2.0
physics:
  gravity: [0, 0, -9.81]
  xsph: true
  xsph_eps: 0.1
integrator:
  name: euler
  dt: 5.0e-4
run:
  end_time: 0.6
output:
  interval: 0.05
