# expect: bad_force_ramp_ramp_time.yaml:12: key 'physics.forces.0.ramp_time': a ramp force needs a ramp_time above 0
scene: {name: bad, dimension: 2}
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0, 0], hi: [0.5, 0.5]}
physics:
  forces:
    - {accel: [1, 0], stop: 1, kind: ramp}
run:
  end_time: 1
