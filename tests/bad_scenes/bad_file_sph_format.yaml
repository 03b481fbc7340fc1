# expect: files/dim3.h5: no libsph seal in its first 512 bytes
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/dim3.h5
      format: sph
run:
  end_time: 1
