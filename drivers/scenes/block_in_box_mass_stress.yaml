# Mass stress run of the seed (3.4.5, Fig. 3.5): block_in_box.yaml with the particle mass
# taken down to m = 1.5e-3. Then rho is about 1.7 kg/m^2 and the viscous acceleration
# mu lap v / rho is 750 times that of the reference (mu dt / (rho h^2) = 0.67): explicit
# Euler (--set integrator.name=euler) gains much energy, the energy-bounded integrator (3.4)
# keeps the total energy decaying. Everything else as in block_in_box.yaml.
scene:
  name: block_in_box_mass_stress
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1.2, 1.2]
walls:
  restitution: 0.01
fluid:
  spacing: 0.03          # 0.6 / 20: the 20 x 20 block
  rest_density: 0
  mass: 1.5e-3           # the stress (reference: 1.125)
  # The seed does not print k. With rho_0 = 0 the settled fluid is an isothermal layer,
  # k drho/dy = -rho g, whose floor density is (M/w) g / k with M/w = 400 * 1.125 / 1.2
  # = 375 kg/m. k = 3 puts that floor density (1226 kg/m^2) at the block's lattice density,
  # so the fluid settles at about its initial spacing instead of filling the box like a gas;
  # the sound speed sqrt(k) = 1.7 m/s gives a sound CFL number sqrt(k) dt / h = 0.12.
  # Kept for the stress: p / rho = k does not depend on the mass.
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
