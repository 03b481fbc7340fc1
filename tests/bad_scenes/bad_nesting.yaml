# expect: bad_nesting.yaml:4: nesting deeper than 16 levels
scene:
  name: bad
x: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]
