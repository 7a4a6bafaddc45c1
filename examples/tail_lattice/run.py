"""Interference quantities of the thin-plate tail by the non-planar steady lattice (JSON on stdout).

    python examples/tail_lattice/run.py [--mach 0.5] [--refine 1]

``--refine r`` multiplies every panel's box counts by r. Quantities (per radian; README.md).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import yaml

from aerotsd.linear.nonplanar import interference_derivatives, panels_from_dicts

HERE = Path(__file__).resolve().parent


def load(path=HERE / "tail_panels.yaml", refine: int = 1):
    """(panels, groups) of the tail file, box counts multiplied by ``refine``."""
    data = yaml.safe_load(Path(path).read_text())
    panels = [replace(p, n_span=p.n_span * refine, n_chord=p.n_chord * refine)
              for p in panels_from_dicts(data["panels"])]
    groups = dict(fin=data["fin"], horizontal_block=data["horizontal_block"],
                  horizontal_tails=data["horizontal_tails"], roll_point=tuple(data["roll_point"]))
    return panels, groups


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mach", type=float, default=0.5)
    ap.add_argument("--refine", type=int, default=1)
    a = ap.parse_args(argv)
    panels, groups = load(refine=a.refine)
    out = interference_derivatives(panels, a.mach, **groups)
    print(json.dumps(dict(mach=a.mach, refine=a.refine, **out), indent=1))


if __name__ == "__main__":
    main()
