# expect: bad_wcsph_kernel.yaml:9: key 'scheme.kernel': kernel 'poly6' is not one the wcsph scheme supports
scene: {name: bad, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0], hi: [0.5, 0.5]}]
scheme:
  name: wcsph
  kernel: poly6
run: {end_time: 1}
