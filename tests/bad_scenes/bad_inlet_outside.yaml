# expect: bad_inlet_outside.yaml:16: key 'boundary.inlets.0.lo': component y: the inlet's face [lo, hi] must lie inside the domain
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0], hi: [0.5, 0.5]}
run:
  end_time: 1
boundary:
  inlets:
    - lo: [0, 0.5]
      hi: [0, 1.5]
      velocity: [1, 0]
