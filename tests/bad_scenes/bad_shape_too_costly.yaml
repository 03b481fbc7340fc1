# expect: bad_shape_too_costly.yaml:28: key 'geometry.shapes.16.of': one evaluation of shape 'a8' visits 511 shapes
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
    - {name: a0, type: sphere, centre: [0.2, 0.2, 0.2], radius: 0.1}
    - {name: b0, type: sphere, centre: [0.3, 0.2, 0.2], radius: 0.1}
    - {name: a1, type: union, of: [a0, b0]}
    - {name: b1, type: union, of: [a0, b0]}
    - {name: a2, type: union, of: [a1, b1]}
    - {name: b2, type: union, of: [a1, b1]}
    - {name: a3, type: union, of: [a2, b2]}
    - {name: b3, type: union, of: [a2, b2]}
    - {name: a4, type: union, of: [a3, b3]}
    - {name: b4, type: union, of: [a3, b3]}
    - {name: a5, type: union, of: [a4, b4]}
    - {name: b5, type: union, of: [a4, b4]}
    - {name: a6, type: union, of: [a5, b5]}
    - {name: b6, type: union, of: [a5, b5]}
    - {name: a7, type: union, of: [a6, b6]}
    - {name: b7, type: union, of: [a6, b6]}
    - {name: a8, type: union, of: [a7, b7]}
    - {name: b8, type: union, of: [a7, b7]}
