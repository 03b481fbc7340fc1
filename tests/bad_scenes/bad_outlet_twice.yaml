# expect: bad_outlet_twice.yaml:17: key 'boundary.outlets.1.face': the face is already boundary.outlets.0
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
  outlets:
    - face: x+
    - face: x+
