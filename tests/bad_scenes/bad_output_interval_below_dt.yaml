# expect: bad_output_interval_below_dt.yaml:16: key 'output.interval': 1e-12 s is shorter than the step integrator.dt 0.001 s
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0, 0], hi: [0.5, 0.5, 0.5]}
integrator:
  dt: 0.001
run:
  end_time: 1
output:
  interval: 1.0e-12
