# expect: bad_motion_table_start.csv:2: the first row's time is 0.5 s
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  blocks:
    - {lo: [0.5, 0], hi: [1, 0.5]}
run:
  end_time: 1
boundary:
  obstacles:
    - {lo: [0.1, 0], hi: [0.3, 0.8]}
  motions:
    - {obstacle: 0, kind: table, file: bad_motion_table_start.csv}
