# expect: bad_motion_periodic.yaml:19: key 'boundary.motions.0.kind': moving bodies are not supported with domain.periodic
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
    - {lo: [0.5, 0], hi: [1, 0.5]}
run:
  end_time: 1
boundary:
  obstacles:
    - {lo: [0.1, 0], hi: [0.3, 0.8]}
  motions:
    - {obstacle: 0, kind: sine, frequency: 1}
