# Horizontal + vertical tail (seed section III.B, Figs. 6-14), steady, M = 0.90, alpha = beta = 0.
# The horizontal-tail-only model (the seed's dash-dot lines): the horizontal block alone (README.md: every choice the
# seed leaves open, and why). Lengths in horizontal-tail root chords (c_r = 1).
name: tail_ht_only_M090
flow: {mach: 0.90, alpha_deg: 0.0, beta_deg: 0.0}
reference: {chord: 1.0}
blocks:
  - name: horizontal
    orientation: horizontal
    origin: [0.0, 0.0, 0.0]
    surfaces:
      - name: ht_left
        planform: {aspect_ratio: 2.42, taper_ratio: 0.20, sweep_le_deg: 45.0, root_chord: 1.0}
        section: biconvex 5.65%
        tip_section: biconvex 4%
        root: [0.0, -0.2]
        side: left
        pivot: 0.5
        n_span: 8
        sections: [0.05, 0.32, 0.57, 0.83]
      - name: hfus
        planform: {root_chord: 1.0, tip_chord: 1.0, semispan: 0.4}
        section: flat plate
        root: [0.0, -0.2]
        n_span: 4
        sections: [0.5]
      - name: ht_right
        planform: {aspect_ratio: 2.42, taper_ratio: 0.20, sweep_le_deg: 45.0, root_chord: 1.0}
        section: biconvex 5.65%
        tip_section: biconvex 4%
        root: [0.0, 0.2]
        pivot: 0.5
        n_span: 8
        sections: [0.05, 0.32, 0.57, 0.83]
    grid: {n_chord: 30, cluster_le: 0.5, cluster_te: 0.3, x_upstream: 8.0, x_downstream: 10.0,
           cluster_tip: 0.3, y_outboard: 3.0, dz0: 0.02, z_far: 8.0, stretch_x: 1.2, stretch_y: 1.2,
           stretch_z: 1.2}
    faces: {ymin: farfield}
run:
  kind: steady
  steady: {method: pseudo, max_iter: 4000, tol: 1.0e-5, s_max: 100.0}   # the default s_max (400) diverges at M = 0.95
