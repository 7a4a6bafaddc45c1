# Horizontal + vertical tail (seed section III.B, Figs. 6-14), rudder rotation, M = 0.90, k = 0.2, alpha = beta = 0.
# Two TSD blocks joined at the plane z = 0.15 by Akima ghost planes (README.md: every choice the
# seed leaves open, and why). Lengths in horizontal-tail root chords (c_r = 1).
name: tail_rudder_M090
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
  - name: vertical
    orientation: vertical
    origin: [0.0, 0.0, 0.15]
    surfaces:
      - name: vfus
        planform: {root_chord: 1.2, tip_chord: 1.2, semispan: 0.2}
        section: flat plate
        root: [-0.33, 0.0]
        n_span: 3
        sections: [0.5]
      - name: fin
        planform: {aspect_ratio: 2.63, taper_ratio: 0.30, sweep_le_deg: 43.0, root_chord: 1.2}
        section: biconvex 5%
        tip_section: biconvex 4%
        root: [-0.33, 0.2]
        control_surfaces: [{name: rudder, hinge_fraction: 0.75, y_start: 0.05, y_end: 0.87}]
        n_span: 10
        sections: [0.10, 0.35, 0.61, 0.89]
    grid: {n_chord: 30, cluster_le: 0.5, cluster_te: 0.3, x_upstream: 7.0, x_downstream: 8.5,
           cluster_tip: 0.3, y_outboard: 1.5, dz0: 0.02, z_far: 5.5, stretch_x: 1.2, stretch_y: 1.2,
           stretch_z: 1.2}
interfaces:
  - {faces: [horizontal.zmax, vertical.ymin]}
run:
  kind: forced
  steady: {method: pseudo, max_iter: 4000, tol: 1.0e-5}
  motion: {kind: control, control: rudder, amplitude_deg: 1.0, reduced_frequency: 0.2}
  steps_per_cycle: 48
  cycles: 3
  max_inner: 6
