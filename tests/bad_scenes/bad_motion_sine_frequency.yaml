# expect: bad_motion_sine_frequency.yaml:18: key 'boundary.motions.0.frequency': a sine motion needs a frequency above 0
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
boundary:
  obstacles:
    - {lo: [0.1, 0], hi: [0.3, 0.8]}
  motions:
    - {obstacle: 0, kind: sine, amplitude: [0.1, 0]}
