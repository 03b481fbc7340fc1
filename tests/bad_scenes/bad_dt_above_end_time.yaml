# expect: bad_dt_above_end_time.yaml:12: key 'integrator.dt': the step 2 s is longer than the run (run.end_time 1 s)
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
  dt: 2
run:
  end_time: 1
