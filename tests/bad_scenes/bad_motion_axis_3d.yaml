# expect: bad_motion_axis_3d.yaml:17: key 'boundary.motions.0.axis': the rotation axis has zero length
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0.5, 0, 0], hi: [1, 0.5, 1]}
run:
  end_time: 1
boundary:
  obstacles:
    - {lo: [0.1, 0, 0], hi: [0.3, 0.8, 1]}
  motions:
    - {obstacle: 0, kind: sine, frequency: 1, angle_amplitude: 0.1, axis: [0, 0, 0]}
