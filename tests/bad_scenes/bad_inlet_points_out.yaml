# expect: bad_inlet_points_out.yaml:18: key 'boundary.inlets.0.velocity': the first layer (half a spacing from the face, downstream) lies outside the domain
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0], hi: [0.5, 0.5]}
run:
  end_time: 1
boundary:
  inlets:
    - lo: [0, 0.1]
      hi: [0, 0.3]
      velocity: [-1, 0]
