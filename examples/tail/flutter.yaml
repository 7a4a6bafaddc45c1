# Horizontal + vertical tail (seed section III.B, Figs. 15-18): flutter from coupled time responses
# at constant Mach number, the dynamic pressure varied (the density held at its sea-level value, the
# speed varied: the equivalent air speed is the true one, KEAS in the outputs), for two models of one
# structure: the combined model (the two-block case steady_M090.yaml at each point's Mach number) and
# the horizontal-tail-only model (the one-block steady_ht_only_M090.yaml), whose fin, rudder and
# vertical fuselage plate move in the same modes (same mass, damping and stiffness) but carry no
# aerodynamic forces (seed). The 29 MYSTRAN modes of structure/ (python make_structure.py writes
# structure/modes.h5) are splined by the parts of structure/structure.yaml, each onto its own surface
# (README.md). Both configurations are mirror symmetric (alpha = beta = 0, the fin in the plane of
# symmetry), so their symmetric and antisymmetric modes do not couple: each family is searched as a
# model of its own (the half-model practice), excited in its first horizontal-tail mode, and a
# configuration's flutter is the lower of its two. The families by the left and right horizontal tails
# (structure/modes.csv): 8 symmetric modes, 21 antisymmetric. Outputs: OUTDIR/<model name>/, and
# OUTDIR/comparison_configurations.csv (each configuration's first flutter over its two families).
name: tail_flutter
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
  structural_g: 0.0
flutter:
  # the bracket starts at 200 m/s (389 KEAS): on a coarse grid our tail's damping changes sign between
  # 175 and 200 m/s (combined) and 150 and 200 m/s (horizontal tail only) at M = 0.90 (README.md); the
  # seed's 1294.0 KEAS (M = 0.90) and 1365.9 KEAS (M = 0.95) are for its own, unpublished structure
  points:
    - {mach: 0.50, density: 1.225, velocity_guess: 200.0}
    - {mach: 0.70, density: 1.225, velocity_guess: 200.0}
    # transonic: the damping can change sign more than once (the horizontal tail's symmetric family at
    # M = 0.95 is unstable near 90-100 m/s, stable at 150-200 m/s), so lower speeds are swept first
    # (at M = 0.85 below the combined model's 142.6-193.2 m/s of M = 0.90 and 0.7)
    - {mach: 0.85, density: 1.225, velocity_guess: 200.0, sweep: [120.0, 160.0]}
    - {mach: 0.90, density: 1.225, velocity_guess: 200.0, sweep: [100.0, 150.0]}
    - {mach: 0.95, density: 1.225, velocity_guess: 200.0, sweep: [80.0, 100.0, 150.0]}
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
