# expect: bad_rotation_axis_zero.yaml:11: key 'fluid.blocks.0.rotation_axis': the rotation axis has zero length
scene: {name: bad}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
      angular_speed: 2
      rotation_axis: [0, 0, 0]
