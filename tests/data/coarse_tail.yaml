# The seed's tail in two blocks (the layout of examples/tail/steady_M095.yaml), coarse: 17,744 nodes,
# about 2 s a steady run. Tests append their own run and output sections.
name: tail
flow: {mach: 0.95}
blocks:
  - name: horizontal
    surfaces:
      - {name: ht_left, planform: {aspect_ratio: 2.42, taper_ratio: 0.2, sweep_le_deg: 45.0}, section: biconvex 5%,
         n_span: 3, root: [0.0, -0.2], side: left, pivot: 0.5}
      - {name: hfus, planform: {root_chord: 1.0, tip_chord: 1.0, semispan: 0.4}, root: [0.0, -0.2], n_span: 2}
      - {name: ht_right, planform: {aspect_ratio: 2.42, taper_ratio: 0.2, sweep_le_deg: 45.0}, section: biconvex 5%,
         n_span: 3, root: [0.0, 0.2], pivot: 0.5}
    grid: {n_chord: 8, x_upstream: 6.0, x_downstream: 7.0, z_far: 3.0, dz0: 0.04, y_outboard: 2.0,
           stretch_x: 1.3, stretch_y: 1.3, stretch_z: 1.3}
    faces: {ymin: farfield}
  - name: vertical
    orientation: vertical
    origin: [0.0, 0.0, 0.15]
    surfaces:
      - {name: vfus, planform: {root_chord: 1.2, tip_chord: 1.2, semispan: 0.2}, root: [-0.33, 0.0], n_span: 2}
      - {name: fin, planform: {aspect_ratio: 2.63, taper_ratio: 0.3, sweep_le_deg: 43.0, root_chord: 1.2},
         section: biconvex 5%, root: [-0.33, 0.2], n_span: 3}
    grid: {n_chord: 8, x_upstream: 4.0, x_downstream: 5.0, z_far: 2.5, dz0: 0.04, y_outboard: 1.0,
           stretch_x: 1.3, stretch_y: 1.3, stretch_z: 1.3}
interfaces:
  - {faces: [horizontal.zmax, vertical.ymin]}
