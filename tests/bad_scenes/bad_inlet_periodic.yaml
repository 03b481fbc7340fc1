# expect: bad_inlet_periodic.yaml:17: key 'boundary.inlets.0.lo': the flow axis x is periodic (domain.periodic)
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0], hi: [1, 0.5]}
run:
  end_time: 1
boundary:
  inlets:
    - lo: [0.1, 0.5]
      hi: [0.1, 0.8]
      velocity: [1, 0]
