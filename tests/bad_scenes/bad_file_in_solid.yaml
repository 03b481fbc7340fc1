# expect: bad_file_in_solid.yaml:11: key 'fluid.files.0.path': files/in_solid.csv:6: point 4 [0.15000000000000002, 0.15000000000000002] lies inside solid boundary.solids.0
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/in_solid.csv
run:
  end_time: 1
geometry:
  shapes:
    - name: disc
      type: sphere
      centre: [0.15, 0.15]
      radius: 0.08
boundary:
  particles: dynamic
  solids:
    - shape: disc
