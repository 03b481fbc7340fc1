# expect: bad_outlet_periodic.yaml:17: key 'boundary.outlets.0.face': axis x is periodic (domain.periodic): its faces wrap, they cannot be an outlet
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
  outlets:
    - face: x+
