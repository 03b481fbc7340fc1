# expect: bad_motion_two_targets.yaml:23: key 'boundary.motions.0.solid': give exactly one of obstacle and solid
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0.5, 0], hi: [1, 0.5]}
run:
  end_time: 1
geometry:
  shapes:
    - {name: paddle, type: box, lo: [0.2, 0], hi: [0.3, 0.8]}
boundary:
  obstacles:
    - {lo: [0.1, 0], hi: [0.3, 0.8]}
  solids:
    - {shape: paddle}
  motions:
    - {obstacle: 0, solid: 0, kind: sine, frequency: 1}
