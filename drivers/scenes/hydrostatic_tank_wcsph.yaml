# 2D hydrostatic tank with the weakly-compressible scheme: refdata/README.md's set-up after
# Adami, Hu & Adams (2012): a tank 2 x 1 with water at rest to depth H = 0.9, g = 1,
# rho_0 = 1000, c_0 = 10 sqrt(g H), spacing 0.02; the exact pressure is p = rho_0 g (H - z).
# Tait EOS, Wendland C2, continuity density, Adami wall particles (scheme.*, boundary.*).
# The column starts at its hydrostatic density (no gravity ramp), and the artificial
# viscosity damps what is left of the start-up. bench/validation/hydrostatic.py compares the
# settled profile. 100 x 45 = 4500 fluid particles.
scene:
  name: hydrostatic_tank_wcsph
  dimension: 2
domain:
  lo: [0, 0]
  hi: [2, 1]
walls:
  open_top: true
fluid:
  spacing: 0.02
  rest_density: 1000
  blocks:
    - lo: [0, 0]
      hi: [2, 0.9]
scheme:
  name: wcsph
  kernel: wendland_c2
  sound_speed: 9.4868   # 10 sqrt(g H)
  artificial_viscosity: 0.1
  density: continuity
  delta: 0.1
  hydrostatic_start: true
boundary:
  particles: adami
kernel:
  # h = 1.5 spacings (support 3): the kernel-gradient lattice moment is then within 0.3 % of
  # the exact -1 (2.6 % short at 1.3), and it sets the interior pressure gradient.
  h_factor: 1.5
physics:
  gravity: [0, -1]
integrator:
  name: euler
  # Acoustic CFL: c_0 dt / h = 9.49 * 5e-4 / 0.03 = 0.16.
  dt: 5.0e-4
run:
  end_time: 6.0
output:
  interval: 0.5
