# SPHERIC benchmark test 2: the MARIN 3D dam break with a box obstacle (Kleefsman et al.
# 2005; bench/validation/refdata/README.md: geometry, probes, measured heights H1-H4 and
# pressures P1-P8). bench/validation/spheric2.py runs it and compares with the measurements.
# Coordinates as in the refdata: x from the downstream wall on the box's side (the water
# column at the other end, x from 1.992 to 3.22), y across the tank (centreline y = 0.5), z up.
# Weakly-compressible SPH: Tait equation of state, continuity density with delta-SPH,
# Wendland C2 kernel (h = 1.3 spacings, support 2.6 spacings), Monaghan artificial viscosity,
# wall particles (Adami, Hu & Adams 2012) outside the tank faces and filling the box.
# spacing 0.025 m: 49 x 40 x 22 = 43 120 water particles and 60 828 wall particles (3 layers
# on the floor and the four sides, 576 in the box); about 12 000 steps to t = 2 s.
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
  # 0.025 m: the column is 49 x 40 x 22 spacings = 1.225 x 1.0 x 0.55 m (1.228 less 0.2 %),
  # 22 particles deep. The finest spacing on which both the depth 0.55 and the width 1.0
  # are whole (0.05 / k); the next, 0.0167, would take four to five times as long. The full
  # run takes 14-18 minutes on 2 idle cores (bench/validation/README.md).
  spacing: 0.025
  rest_density: 1000
  # p = max(0, Tait): the splash breaks into fragments whose continuity density falls
  # (to 200-600 kg/m^3) as they spread; with Tait's tension, down to -B = -156 kPa, they
  # pull together at 20-40 m/s until the run blows up (at t = 0.76 s at spacing 0.0322,
  # 0.61 s with semi-implicit Euler). Water does not hold that tension; clamped, the runs at
  # 0.05 and 0.0322 reach t = 2 s with the energy never above its start.
  clamp_negative_pressure: true
  blocks:
    # The column on that lattice (bench/validation/spheric2.py builds it the same way for
    # any spacing): flush with the back wall x = 3.22, so the door is at 1.995 (1.992 in
    # the experiment); the full width; 22 layers deep.
    - lo: [1.995, 0, 0]
      hi: [3.22, 1.0, 0.55]
kernel:
  h_factor: 1.3     # h = 0.0325 m, support 2h = 0.065 m (about 75 neighbours)
scheme:
  name: wcsph
  kernel: wendland_c2
  # c0 = 10 sqrt(2 g H) = 10 sqrt(2 * 9.81 * 0.55) = 32.9 m/s: ten times the fastest free
  # fall of the column, so the density stays within about 1 % of rho_0 (Mach <= 0.1 for
  # the surge's 3-4 m/s). Given explicitly so that the time step does not depend on the
  # column the lattice fills.
  sound_speed: 33.0
  eos_exponent: 7
  # Monaghan alpha, the low end of the 0.01-0.05 used for this case: the least added
  # dissipation (its viscosity, about alpha c0 h / 10 = 2e-3 m^2/s, is still 2 000 times
  # water's) with which the run stays stable.
  artificial_viscosity: 0.02
  # Continuity density: no deficit at the free surface, where a summation density reads
  # low; delta-SPH's density diffusion damps the pressure noise the continuity equation
  # carries.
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
    # lo + (i + 1/2) s, each size rounded to whole spacings: 6 x 16 x 6 = 0.15 x 0.40 x
    # 0.15 m, the face kept at x = 0.8245, centred on the box's y = 0.4965, on the floor.
    - lo: [0.6745, 0.2965, 0]
      hi: [0.8245, 0.6965, 0.15]
physics:
  gravity: [0, 0, -9.81]
  # Under wcsph this turns on the artificial viscosity (fluid.viscosity is not used).
  viscosity: true
integrator:
  # Leap-frog (4.18-4.20), second order. Without the pressure clamp, semi-implicit Euler's
  # total energy grows from the impact on the box on (by 9 % at t = 0.6 s at spacing 0.0322)
  # and leap-frog's does not, though it too blows up later. The step is chosen by the rule
  # dt = cfl min(h / (c0 + |v|max), sqrt(h / |a|max)): with cfl 0.2 the acoustic number
  # c0 dt / h stays below 0.2 (dt <= 2.0e-4 s here, about 12 000 steps to t = 2 s).
  name: leapfrog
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
