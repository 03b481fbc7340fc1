# The seed's reference run (docs/METHOD.md, "The seed's experiments", seed 3.4.5, Fig. 3.4): a
# 20 x 20 block of 400 particles falls in a square box of width w = 1.2; rho_0 = 0 (pure
# repulsion, p = k rho), m = 1.125, mu = 1, XSPH eps = 0.4, walls keep 1 % of the normal
# velocity, dt = 4e-3, energy-bounded two-step Euler (3.4). Claim to test: with these
# parameters alpha stays near 1 and the result matches plain Euler (--set integrator.name=euler).
scene:
  name: block_in_box
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1.2, 1.2]
walls:
  restitution: 0.01
fluid:
  spacing: 0.03          # 0.6 / 20: the 20 x 20 block
  rest_density: 0
  mass: 1.125            # kg/m in 2D; lattice density m / spacing^2 = 1250 kg/m^2
  # The seed does not print k. With rho_0 = 0 the settled fluid is an isothermal layer,
  # k drho/dy = -rho g, whose floor density is (M/w) g / k with M/w = 400 * 1.125 / 1.2
  # = 375 kg/m. k = 3 puts that floor density (1226 kg/m^2) at the block's lattice density,
  # so the fluid settles at about its initial spacing instead of filling the box like a gas;
  # the sound speed sqrt(k) = 1.7 m/s gives a sound CFL number sqrt(k) dt / h = 0.12.
  stiffness: 3
  viscosity: 1
  blocks:
    - lo: [0.3, 0.5]
      hi: [0.9, 1.1]
kernel:
  # h = 2 * 0.03 = 0.06 m, from the spacing: the seed's printed h = 3.2e-3 cannot hold 400
  # particles in this box with neighbours and is read as a typo (docs/METHOD.md).
  h_factor: 2
physics:
  gravity: [0, -9.81]
  xsph: true
  xsph_eps: 0.4
integrator:
  name: energy-bounded
  dt: 4.0e-3
run:
  end_time: 4
output:
  interval: 0.04
