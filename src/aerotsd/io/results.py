"""results.h5: resolved case, versions, run statistics, grid, solution, surface loads, histories."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from .case import case_to_yaml


def _put(group, name, value):
    if value is None:
        return
    arr = np.asarray(value)
    if np.iscomplexobj(arr):
        group.create_dataset(name + "_re", data=arr.real)
        group.create_dataset(name + "_im", data=arr.imag)
    else:
        group.create_dataset(name, data=arr)


def _grid_group(gr, g) -> None:
    for name in ("xi", "y", "z", "xi_f", "y_f", "z_f", "a_n", "b_n"):
        _put(gr, name, getattr(g, name))
    gr.attrs.update(i_le=g.i_le, i_te=g.i_te, j_tip=g.j_tip, j0=g.j0, kc=g.kc)
    _put(gr, "surf", g.surf)
    _put(gr, "x_nodes", g.x_nodes())


def write_results(res, path: Path) -> None:
    """Write everything computed so far (a diverged run keeps its partial histories).

    Every block: ``blocks/<name>/{grid, solution, steady}`` with its orientation and origin;
    every surface: ``surfaces/<name>`` (Cp on both sides at its span nodes, section and total
    loads in the global frame). A one-block case also keeps the top-level ``grid``, ``solution``
    and ``steady`` groups of earlier versions.
    """
    with h5py.File(path, "w") as f:
        f.attrs["aerotsd_version"] = res.stats.get("version", "")
        f.attrs["case_yaml"] = case_to_yaml(res.case)
        f.attrs["run_stats"] = json.dumps(res.stats)
        f.attrs["status"] = "diverged" if res.error else "ok"
        if res.error:
            f.attrs["error"] = res.error
        f.attrs["reference_chord"] = res.c_ref
        f.attrs["units"] = "lengths in root chords, time in c_r/U, potential in U c_r"
        bl = f.create_group("blocks")
        for b, bm in enumerate(res.blocks):
            gb = bl.create_group(bm.name)
            gb.attrs["orientation"] = bm.orientation
            gb.attrs["origin"] = bm.origin
            _grid_group(gb.create_group("grid"), bm.grid)
            sol = gb.create_group("solution")
            _put(sol, "phi", bm.solver.phi)
            _put(sol, "gamma_wake", bm.solver.gam)
            if res.block_loads is not None:
                st = gb.create_group("steady")
                for k in ("cp_up", "cp_lo", "cl", "cm"):
                    _put(st, k, getattr(res.block_loads[b], k))
        if res.surface_loads:
            sg = f.create_group("surfaces")
            for name, s in res.surface_loads.items():
                g = sg.create_group(name)
                g.attrs.update(block=s.block, area=s.area, CN=s.CN)
                for k in ("cols", "eta", "xc", "cp_pos", "cp_neg", "cn", "force", "moment", "normal"):
                    _put(g, k, getattr(s, k))
                if s.hinge is not None:
                    g.attrs["hinge_moment"] = s.hinge
                for c, v in s.controls.items():
                    g.attrs[f"hinge_moment_{c}"] = v
            sg.attrs["convention"] = ("per unit dynamic pressure, root chords: forces / c_r^2, moments / c_r^3 about "
                                      "the global origin; cp_pos / cp_neg on the +z_b / -z_b sides (upper / lower, or "
                                      "left / right of a vertical surface)")
        st = f.create_group("steady")
        _put(st, "rms", np.array(res.steady.rms))
        st.attrs["converged"] = bool(res.steady.converged)
        st.attrs["iterations"] = int(res.steady.iterations)
        if res.steady.block_drop:
            st.attrs["residual_drop_per_block"] = np.array(res.steady.block_drop)
            st.attrs["blocks"] = [b.name for b in res.blocks]
        if res.steady_loads is not None:
            st.attrs["CL"], st.attrs["CM"] = res.steady_loads.CL, res.steady_loads.CM
        if not res.multiblock:
            g = res.grid
            _grid_group(f.create_group("grid"), g)
            sol = f.create_group("solution")
            _put(sol, "phi", res.solver.phi)
            _put(sol, "gamma_wake", res.solver.gam)
            if res.steady_loads is not None:
                L = res.steady_loads
                for k in ("cp_up", "cp_lo", "cl", "cm"):
                    _put(st, k, getattr(L, k))
        if res.forced is not None:
            fo = f.create_group("forced")
            h = res.forced
            for k in ("t", "q", "CL", "CM", "inner", "rms"):
                _put(fo, k, np.array(getattr(h, k)))
            hg = fo.create_group("harmonics")
            hg.attrs["convention"] = "first harmonic per unit motion (per radian for pitch/control), e^{i omega t}"
            for k, v in h.harmonics.items():
                _put(hg, k, v)


def read_results(path: Path) -> dict:
    """A plain nested dict of the file (for post-processing and tests)."""
    out = {}
    with h5py.File(path, "r") as f:
        out["attrs"] = dict(f.attrs)

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        f.visititems(visit)
    return out
