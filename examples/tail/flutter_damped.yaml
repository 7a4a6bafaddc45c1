# Horizontal + vertical tail: flutter with structural damping g = 0.03 (zeta = 0.015 in every mode),
# the clearance practice, at the seed's two transonic Mach numbers: the four models, structure and
# response settings of flutter.yaml (README.md there), only the damping and the points differ. With
# g = 0 several transonic branches hover within 0.005 of zero damping over tens of m/s, and each
# lightly loaded mode drifting a few thousandths below zero is a flutter point; with g = 0.03 the
# crossings fall where the air's damping reaches -0.015, on the steep parts of the branches.
name: tail_flutter_damped
models:
  - {name: combined_sym, configuration: combined, case: steady_M090.yaml,
     modes: &sym [4, 7, 10, 13, 16, 17, 21, 24], excite_mode: 4}
  - {name: combined_anti, configuration: combined, case: steady_M090.yaml,
     modes: &anti [1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 18, 19, 20, 22, 23, 25, 26, 27, 28, 29], excite_mode: 3}
  - {name: ht_only_sym, configuration: ht_only, case: steady_ht_only_M090.yaml, exclude: [vfus, fin, rudder],
     modes: *sym, excite_mode: 4}
  - {name: ht_only_anti, configuration: ht_only, case: steady_ht_only_M090.yaml, exclude: [vfus, fin, rudder],
     modes: *anti, excite_mode: 3}
structure:
  source: structure/modes.h5
  parts: structure/structure.yaml     # length_scale 1.6 m per root chord from there
  structural_g: 0.03
flutter:
  # the g = 0 crossings (flutter.yaml) were at 142-195 m/s (M = 0.90) and 78-201 m/s (0.95); with
  # zeta = 0.015 added they move up: the sweeps sample from about those speeds
  points:
    - {mach: 0.90, density: 1.225, velocity_guess: 250.0, sweep: [150.0, 200.0]}
    - {mach: 0.95, density: 1.225, velocity_guess: 250.0, sweep: [100.0, 150.0, 200.0]}
  steps_per_period: 12   # of the highest mode kept (antisymmetric 102.4 Hz, symmetric 82.6 Hz): dt_s = 0.81 / 1.01 ms
  periods: 6.0           # of the lowest mode kept (10.2 / 15.7 Hz): 722 / 378 steps per response; with all 29 modes 3-4 periods did not resolve the flutter mode from its neighbours 2 Hz away, 5-8 agreed (README.md)
  max_inner: 12
  # a mode more than 5e-4 below its in-vacuo damping is growing, not unloaded: at M = 0.95 the
  # symmetric 55 Hz mode grows at -0.0023 with 17 % of the record; the other modes passed over below
  # their in-vacuo damping were at most 0.0012 below it and held under 1 % of the record (weak anyway)
  unloaded_growth_tol: 5.0e-4
  # a growing mode counts only if the record's later part (20 % of the window less) has it again: at M = 0.90
  # and 0.95 the symmetric families' 6-period records gave growing poles beside the dominant decaying
  # mode (zeta -0.05 to -0.07, 2-5 % of the record) where 16-period records decay throughout (README.md)
  confirm_window: 0.2
  extra_order: 10        # pencil poles beyond 2 per mode: the critical damping changes by < 5e-4 from 6 to 26 here, 2 was an outlier (README.md)
  # the linear cross-check (--aero dlm, M < 1): 16 strips per root chord of span (12 per tail, 16 on the
  # fin), 12 chordwise boxes (a box edge on the rudder's hinge line at 75 % chord)
  dlm: {n_span: 16, n_chord: 12}
output:
  title: "Horizontal + vertical tail: flutter at constant Mach number"
