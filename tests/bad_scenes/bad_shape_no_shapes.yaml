# expect: bad_shape_no_shapes.yaml:10: key 'fluid.blocks.0.shape': no shape is named 'ball' (geometry.shapes is empty)
scene: {name: bad}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
      shape: ball
