# expect: bad_too_many_particles.yaml:9: key 'fluid.emitters': the run would hold 1e+12 particles; the limit is 4.29e+09
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  emitters:
    - {lo: [0, 0, 0.5], hi: [0.5, 0.5, 1], rate: 1.0e+12, start: 0}
run:
  end_time: 1
