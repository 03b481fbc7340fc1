# SPHERIC benchmark test 2: the MARIN 3D dam break with a box obstacle (Kleefsman et al.
# 2005; /work/shared/refdata/README.md: geometry, probes, measured heights H1-H4 and
# pressures P1-P8). bench/validation/spheric2.py runs it and compares with the measurements.
# Coordinates as in the refdata: x from the downstream wall on the box's side (the water
# column at the other end, x from 1.992 to 3.22), y across the tank (centreline y = 0.5), z up.
# Weakly-compressible SPH: Tait equation of state, continuity density with delta-SPH,
# Wendland C2 kernel (h = 1.3 spacings, support 2.6 spacings), Monaghan artificial viscosity,
# wall particles (Adami, Hu & Adams 2012) outside the tank faces and filling the box.
# spacing 0.0322 m: 38 x 31 x 17 = 20 026 water particles, WALLS wall particles;
# STEPS steps to t = 2 s (bench/validation/README.md: the run time).
scene:
  name: spheric_test2
  dimension: 3
domain:
  # The tank, 3.22 x 1.0 x 1.0 m.
  lo: [0, 0, 0]
  hi: [3.22, 1.0, 1.0]
walls:
  box: true
  # The tank has no roof: wall particles on the floor and the four sides only.
  open_top: true
  # The collision put-back stays as a safety net behind the wall particles.
  restitution: 0.01
fluid:
  # 0.0322 m = 3.22 / 100: the wall lattice runs unbroken along the tank (its faces hold
  # whole spacings: 100 x 31), the box's 0.161 m is 5 spacings, and the column is
  # 38 x 31 x 17 spacings = 1.2236 x 0.9982 x 0.5474 m (1.228 x 1.0 x 0.55 less 0.4 %, 0.2 %
  # and 0.5 %). The finest such spacing whose 2 s run fits in half an hour on 2 cores
  # (bench/validation/README.md).
  spacing: 0.0322
  rest_density: 1000
  blocks:
    # The column on that lattice (bench/validation/spheric2.py builds it the same way for
    # any spacing): flush with the back wall x = 3.22, so the door is at 1.9964 (1.992 in
    # the experiment); centred across the tank; 17 layers deep.
    - lo: [1.9964, 0.0009, 0]
      hi: [3.22, 0.9991, 0.5474]
kernel:
  h_factor: 1.3     # h = 0.0419 m, support 2h = 0.0837 m (about 75 neighbours)
scheme:
  name: wcsph
  kernel: wendland_c2
  # c0 = 10 sqrt(2 g H) = 10 sqrt(2 * 9.81 * 0.55) = 32.9 m/s: ten times the fastest free
  # fall of the column, so the density stays within about 1 % of rho_0 (Mach <= 0.1 for
  # the surge's 3-4 m/s). Given explicitly so that the time step does not depend on the
  # column the lattice fills.
  sound_speed: 33.0
  eos_exponent: 7
  # Monaghan alpha: enough to keep the pressure field smooth at c0 = 33 m/s without the
  # spread front of alpha = 0.1 (0.01-0.05 is the range used for this case).
  artificial_viscosity: 0.02
  # Continuity density does not lose mass near the free surface and the walls as summation
  # does; delta-SPH's density diffusion removes the pressure noise it would carry.
  density: continuity
  delta: 0.1
  # The column starts at rest in its hydrostatic state (rho from p = rho_0 g (H - z)), so
  # the release is the only transient, as when the door opens in the experiment.
  hydrostatic_start: true
boundary:
  # Wall particles whose pressure is extrapolated from the fluid (with the hydrostatic term):
  # no penetration and a full kernel support at the floor, the tank walls and the box.
  particles: adami
  layers: 0         # auto: ceil(2.6) = 3 layers
  obstacles:
    # The box, 0.161 x 0.403 x 0.161 m on the floor, x from 0.6635 to 0.8245; P1-P4 sit on
    # its face x = 0.8245, the one the surge strikes. Filled with wall particles at
    # lo + (i + 1/2) s: 5 x 13 x 5, the 0.403 m width (12.5 spacings) rounded to 13
    # (0.4186 m, y from 0.2872 to 0.7058), centred on the box's y = 0.4965.
    - lo: [0.6635, 0.2872, 0]
      hi: [0.8245, 0.7058, 0.161]
physics:
  gravity: [0, 0, -9.81]
  # Under wcsph this turns on the artificial viscosity (fluid.viscosity is not used).
  viscosity: true
integrator:
  # Semi-implicit Euler (4.16, 4.17), the step chosen each step by the CFL rule
  # dt = cfl min(h / (c0 + |v|max), sqrt(h / |a|max)): with cfl 0.2 the acoustic number
  # c0 dt / h stays below 0.2 (dt <= 2.5e-4 s here).
  name: euler
  adaptive: true
  cfl: 0.2
  dt: 1.0e-3        # the largest step; the CFL rule is always below it
run:
  end_time: 2.0
output:
  # 201 snapshots: the heights and P1 are read from each. The wall-particle flag `boundary`
  # is always written; the state a restart needs (velocity, mass, id, density) is too.
  interval: 0.01
  fields: [position, pressure]
