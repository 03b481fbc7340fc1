# 2D wave flume with a piston wave maker (boundary.motions): still water h = 0.3 m deep in a
# flume 6 m long; a piston (a box of Adami wall particles, boundary.obstacles.0) moves in a
# sine of amplitude 0.02 m (stroke S = 0.04 m) at 1 Hz. Linear wave-maker theory (Biesel):
# omega^2 = g k tanh(k h) gives k = 4.6 1/m (wavelength 1.37 m, kh = 1.38) and
# H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh) = 1.30, so H = 0.052 m. The gauge `g1` is
# 2.8 m (two wavelengths) from the piston; the waves reach it after about 3 s (the group
# speed is 0.92 m/s) and their reflection from the far wall not before 9.5 s, so the run
# ends at 9 s. bench/validation/wave_flume.py measures the height at the gauge against
# Biesel's. Wendland C2, h = 1.5 spacings, continuity density with delta-SPH, c_0 = 12 m/s
# (the piston moves at 0.13 m/s at most: Mach 0.01). 2 000 fluid particles at spacing 0.03.
scene:
  name: wave_flume_2d
  dimension: 2
domain:
  lo: [0, 0]
  hi: [6.2, 0.6]
walls:
  open_top: true
fluid:
  spacing: 0.03
  rest_density: 1000
  blocks:
    - lo: [0.18, 0]
      hi: [6.2, 0.3]
scheme:
  name: wcsph
  kernel: wendland_c2
  sound_speed: 12
  artificial_viscosity: 0.02
  density: continuity
  delta: 0.1
  hydrostatic_start: true
boundary:
  particles: adami
  obstacles:
    - lo: [0.06, 0]      # the piston at rest: 4 spacings thick, above the water
      hi: [0.18, 0.6]
  motions:
    - obstacle: 0
      kind: sine
      amplitude: [0.02, 0]
      frequency: 1.0
kernel:
  h_factor: 1.5
physics:
  gravity: [0, -9.81]
integrator:
  name: euler
  # Acoustic CFL: c_0 dt / h = 12 * 9e-4 / 0.045 = 0.24.
  dt: 9.0e-4
run:
  end_time: 9.0
output:
  interval: 1.0
probes:
  interval: 0.02
  list:
    - name: g1
      kind: gauge
      point: [3.0, 0.1]
      end: [3.0, 0.55]
