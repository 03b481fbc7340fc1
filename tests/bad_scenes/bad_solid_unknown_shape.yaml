# expect: bad_solid_unknown_shape.yaml:15: key 'boundary.solids.0.shape': no shape is named 'bal' in geometry.shapes
scene: {name: bad}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
run: {end_time: 1}
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
geometry:
  shapes:
    - {name: ball, type: sphere, centre: [0.7, 0.7, 0.7], radius: 0.1}
boundary:
  solids:
    - shape: bal
