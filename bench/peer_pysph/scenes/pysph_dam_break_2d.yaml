# PySPH 1.0b2's example dam_break_2d (pysph/examples/dam_break_2d.py, default scheme wcsph),
# rebuilt for the weakly-compressible scheme, for bench/peer_pysph/peer_pysph.py: a column
# a = 1 m wide and 2a high (Martin & Moyce's n^2 = 2) in a 4 m tank.
#
# PySPH's tank (get_2d_tank, dx = 0.03, 4 layers): wall particles at x = 0, -0.03, -0.06,
# -0.09 (back), x = 4.02 ... 4.11 (far end), y = 0 ... -0.09 (floor), side walls up to
# y = 4.11, open roof: 1 660 particles. Its column (get_2d_block, shifted by dx): 34 x 67 =
# 2 278 particles from (0.03, 0.03) to (1.03, 2.03), at 1/33 = 0.0303 m (linspace) rather
# than dx, with m = rho_0 dx^2. Here the same 34 x 67 particles at dx = 0.03 from
# (0.03, 0.03), so the column ends 0.01 m short of PySPH's at the top and the front, and the
# tank's wall particles are PySPH's: the domain faces lie half a spacing inside them.
#
# PySPH's constants: rho_0 = 1000, m = rho_0 dx^2 = 0.9 kg/m, h = 1.3 dx = 0.039 m,
# c_0 = 10 sqrt(2 g 2) = 62.6418 m/s, Tait gamma = 7, artificial viscosity alpha = 0.1
# (beta = 0), continuity density without delta-SPH, dt = 0.125 h / c_0 = 7.78234e-5 s
# (fixed: PySPH runs with --no-adaptive-timestep --n-damp 0). PySPH's PEC integrator makes
# one rate evaluation a step, like leapfrog here.
# The kernel is the same function in both codes: PySPH's WendlandQuintic is Wendland's C2
# function (1 - q/2)^4 (2q + 1), support 2h, this library's wendland_c2.
# Differences that remain (bench/peer_pysph/README.md): PySPH's XSPH (eps = 0.5; off here,
# see physics), PySPH's h follows the density (update_h, Ferrari) where it is fixed here,
# the sound speed in the artificial viscosity (PySPH: the pair's mean local c; here c_0).
# Both codes' wall particles follow the continuity equation with their density clamped at
# rho_0 (PySPH's Hughes & Graham correction, this library's dynamic walls).
scene:
  name: pysph_dam_break_2d
  dimension: 2
domain:
  lo: [0.015, 0.015]
  hi: [4.005, 4.125]
walls:
  box: true
  open_top: true
fluid:
  spacing: 0.03
  rest_density: 1000
  mass: 0.9              # rho_0 dx^2 (kg per metre of depth), PySPH's m
  clamp_negative_pressure: false
  blocks:
    - lo: [0.015, 0.015]
      hi: [1.04, 2.03]
kernel:
  h_factor: 1.3
physics:
  gravity: [0, -9.81]
  viscosity: true
  # PySPH's WCSPHScheme adds XSPH with eps = 0.5 as a correction of the advection
  # velocity only (dx/dt = v + eps sum ...; the particle keeps its velocity). This library's
  # XSPH (2.18) replaces the velocity itself, a viscosity that at eps = 0.5 holds the
  # surge back (2D case: the fluid's largest x at t = 0.47 s 1.56 m, without it 2.63 m):
  # it stays off here.
  xsph: false
scheme:
  name: wcsph
  kernel: wendland_c2
  sound_speed: 62.6418390534633
  eos_exponent: 7
  artificial_viscosity: 0.1
  density: continuity
  delta: 0
boundary:
  particles: dynamic
  layers: 4
integrator:
  name: leapfrog
  dt: 7.782338567421856e-05
run:
  # 9 000 steps: t = 0.7004 s, T = t sqrt(2 g / a) = 3.10, past Martin & Moyce's points
  # with T <= 3.
  end_time: 0.7005
output:
  interval: 0.007782338567421856  # 100 steps
