# expect: bad_wcsph_no_sound_speed.yaml:1: key 'scheme.sound_speed': cannot be derived (no gravity and no initial velocity)
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
physics: {gravity: [0, 0]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme: {name: wcsph}
run: {end_time: 1}
