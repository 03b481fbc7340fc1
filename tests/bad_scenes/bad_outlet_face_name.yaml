# expect: bad_outlet_face_name.yaml:16: key 'boundary.outlets.0.face': value 'top' is not a domain face name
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
    - face: top
