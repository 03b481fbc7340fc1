# expect: bad_force_sine_frequency.yaml:12: key 'physics.forces.0.frequency': a sine force needs a frequency above 0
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
    - {accel: [1, 0], stop: 1, kind: sine}
run:
  end_time: 1
