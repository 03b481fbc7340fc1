# PySPH 1.0b2's example dam_break_3d (pysph/examples/dam_break_3d.py with
# _db_geometry.DamBreak3DGeometry), rebuilt for the weakly-compressible scheme: the SPHERIC
# test 2 tank as PySPH sets it up, for bench/peer_pysph/peer_pysph.py.
#
# PySPH's particles sit on one lattice x, y, z = k dx (dx = 0.02 m) with the tank's inner
# wall particles at x = 0, y = +-0.5, z = 0 and the far wall at x = 3.22, one more layer
# outside each (nboundary_layers = 1 adds a ghost layer to the wall layer: 2 layers), the
# roof open, side walls up to z = 1.02. Fluid at 0 < x <= 1.228, |y| < 0.5, 0 < z <= 0.55:
# 61 x 49 x 27 = 80 703 particles. Obstacle: a block of wall particles at
# 2.42 <= x <= 2.58, |y| <= 0.2, 0 < z <= 0.161 (9 x 21 x 8 = 1 512; PySPH's centre
# x = 2.5, size 0.16 x 0.4 x 0.161). Tank wall particles: 60 836.
# Here the domain faces lie half a spacing inside the wall particles, where this library's
# lattices put fluid at lo + (i + 1/2) dx and wall layers at lo - (l + 1/2) dx: every fluid,
# wall and obstacle particle is at PySPH's position.
#
# PySPH's constants: rho_0 = 1000, m = rho_0 dx^3, h = hdx dx with hdx = 1.3,
# c_0 = 10 sqrt(2 g 0.55) = 32.8497 m/s, Tait gamma = 7, artificial viscosity alpha = 0.25
# (beta = 0), continuity density without delta-SPH, dt = 0.25 h / (1.1 c_0) = 1.79883e-4 s
# (the example's starting step; the benchmark runs PySPH with it fixed:
# --no-adaptive-timestep --n-damp 0). PySPH's EPEC integrator is this library's midpoint
# (two rate evaluations a step in both).
# The kernel is the same function in both codes: PySPH's WendlandQuintic is Wendland's C2
# function (1 - q/2)^4 (2q + 1), support 2h, this library's wendland_c2.
# Differences that remain (bench/peer_pysph/README.md): PySPH's XSPH (eps = 0.5; off here,
# see physics), the sound speed in the artificial viscosity (PySPH: the pair's mean local c;
# here c_0). Both codes' wall particles follow the continuity equation with their density
# clamped at rho_0 (PySPH's Hughes & Graham correction, this library's dynamic walls).
scene:
  name: pysph_dam_break_3d
  dimension: 3
domain:
  lo: [0.01, -0.49, 0.01]
  hi: [3.21, 0.49, 1.03]
walls:
  box: true
  open_top: true
fluid:
  spacing: 0.02
  rest_density: 1000
  mass: 0.008            # rho_0 dx^3, PySPH's m
  clamp_negative_pressure: false
  blocks:
    - lo: [0.01, -0.49, 0.01]
      hi: [1.235, 0.49, 0.555]
kernel:
  h_factor: 1.3
physics:
  gravity: [0, 0, -9.81]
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
  sound_speed: 32.849657532461435
  eos_exponent: 7
  artificial_viscosity: 0.25
  density: continuity
  delta: 0
boundary:
  particles: dynamic
  layers: 2
  obstacles:
    - lo: [2.41, -0.21, 0.01]
      hi: [2.59, 0.21, 0.17]
integrator:
  name: midpoint
  dt: 1.7988287711223936e-4
run:
  end_time: 6.0
output:
  interval: 0
