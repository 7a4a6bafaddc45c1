# Finite-element model of the horizontal + vertical tail (seed section III.B, Fig. 15): CQUAD4 plates on
# the case's surfaces, edge beams, all-moving horizontal tails on pivots, a rudder on a hinge, clamped at
# the bottom node of the vertical fuselage's leading-edge line. The sizing rule and why: ../README.md.
# Generator: aerotsd.structure.assembly (python examples/tail/make_structure.py).
case: ../steady_M090.yaml
length_scale: 1.6          # m per case length unit: the horizontal tail's root chord (../README.md)
material: {E: 71.7e9, nu: 0.33, rho: 2810.0}     # aluminium 7075
thickness_factor: 0.37     # plate thickness = factor x local aerofoil thickness (fuselage plates: x ratio x c_r)
minimum_thickness: 0.002   # m, no plate thinner (leading and trailing edges of the biconvex sections)
orthotropy: {E2_ratio: 0.132, G12_ratio: 0.139}   # tails: E1 = E along the mid-chord line (../README.md)
n_modes: 29
parts:
  - {name: ht_left, surface: ht_left, chord: {n: 16}, span: {n: 16}}
  - {name: ht_right, surface: ht_right, chord: {n: 16}, span: {n: 16}}
  # the horizontal fuselage plate: nodes where the vertical fuselage's bottom edge meets it (y = 0)
  - {name: hfus, surface: hfus, thickness: {ratio: 0.0565},
     chord: {stations: [0.0, 0.02, 0.07, 0.12, 0.17, 0.22, 0.27, 0.32, 0.37, 0.42, 0.47, 0.5, 0.52, 0.57, 0.62, 0.67, 0.72, 0.77, 0.82, 0.87, 0.935, 1.0]},
     span: {n: 8, breaks: [0.2]}}
  # the vertical fuselage plate continued down to the horizontal one (z = 0); aerodynamically it starts
  # at the interface plane z = 0.15
  - {name: vfus, surface: vfus, thickness: {ratio: 0.05}, chord: {n: 24}, span: {n: 8, range: [-0.15, 0.2]}}
  - {name: fin, surface: fin, split: rudder, chord: {n: 24}, span: {n: 20}}
merge: [[hfus, vfus], [vfus, fin]]
beams:   # the fuselage frames and longerons, the tails' root ribs: rectangular aluminium tubes, case
         # length units (width in the part's plane, height along its normal, wall)
  - {name: keel, part: vfus, edge: root, box: [0.16, 0.16, 0.006]}
  - {name: fin_root_frame, part: vfus, edge: tip, box: [0.16, 0.16, 0.006]}
  - {name: vfus_front_frame, part: vfus, edge: le, box: [0.16, 0.16, 0.006]}
  - {name: vfus_rear_frame, part: vfus, edge: te, box: [0.16, 0.16, 0.006]}
  - {name: hfus_left_frame, part: hfus, edge: root, box: [0.16, 0.08, 0.006]}
  - {name: hfus_right_frame, part: hfus, edge: tip, box: [0.16, 0.08, 0.006]}
  - {name: hfus_front_frame, part: hfus, edge: le, box: [0.16, 0.08, 0.006]}
  - {name: hfus_rear_frame, part: hfus, edge: te, box: [0.16, 0.08, 0.006]}
  - {name: ht_left_root_rib, part: ht_left, edge: root, box: [0.04, 0.04, 0.003]}
  - {name: ht_right_root_rib, part: ht_right, edge: root, box: [0.04, 0.04, 0.003]}
joints:  # springs: k = I_axis (2 pi f)^2, f the rigid rotation frequency on a fixed support
  - {name: ht_left_pivot, kind: pivot, moving: ht_left, fixed: hfus, frequency_hz: 20.0}
  - {name: ht_right_pivot, kind: pivot, moving: ht_right, fixed: hfus, frequency_hz: 20.0}
  - {name: rudder_hinge, kind: hinge, moving: rudder, fixed: fin, frequency_hz: 40.0}
clamp: {part: vfus, xi: 0.0, y: -0.15}
