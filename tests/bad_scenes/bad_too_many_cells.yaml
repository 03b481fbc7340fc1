# expect: bad_too_many_cells.yaml:8: key 'fluid.spacing': the grid would have
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 1.0e-6
  blocks:
    - {lo: [0, 0, 0], hi: [0.5, 0.5, 0.5]}
run:
  end_time: 1
