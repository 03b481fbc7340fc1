# expect: bad_shape_unknown_name.yaml:10: key 'fluid.blocks.0.shape': no shape is named 'nope' in geometry.shapes
scene: {name: bad}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
      shape: nope
geometry:
  shapes:
    - {name: ball, type: sphere, centre: [0.2, 0.2, 0.2], radius: 0.1}
