# expect: bad_file_digest.yaml:12: key 'fluid.files.0.digest': the file files/behind_plane.csv has digest bbd77724b4b040b5, the scene gives 0123456789abcdef
scene:
  name: bad
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.1
  files:
    - path: files/behind_plane.csv
      digest: "0123456789abcdef"
run:
  end_time: 1
