# expect: bad_no_fluid.yaml:7: key 'fluid.blocks': the scene has no fluid: give at least one block (fluid.blocks), emitter (fluid.emitters) or inlet (boundary.inlets)
scene:
  name: bad
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
run:
  end_time: 1
