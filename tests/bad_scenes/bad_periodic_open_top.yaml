# expect: bad_periodic_open_top.yaml:8: key 'walls.open_top': the open top lies on periodic axis y
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
  periodic: [y]
walls:
  open_top: true
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
run: {end_time: 1}
