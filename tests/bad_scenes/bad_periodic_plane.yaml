# expect: bad_periodic_plane.yaml:11: key 'walls.planes.0.normal': the wall plane faces along periodic axis x
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [x]
walls:
  planes:
    # a slope whose normal has an x part cuts the period
    - point: [0, 0.2]
      normal: [0.2, 1]
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0.3], hi: [0.5, 0.5]}]
run: {end_time: 1}
