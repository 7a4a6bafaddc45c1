"""Property-based fuzzing of case files (issue 14): every generated or mutated case file either
validates (and then sets up: geometry, grid, solver) or stops with a ValueError (CaseError,
GeometryError, GridError) whose message names the field that was changed; never another exception.

Kinds of damage: a value of the wrong type, an out-of-range number (negative, zero, huge, NaN,
infinite), a missing key, an unknown key, broken YAML (characters inserted, text cut short), binary
garbage, and YAML documents that are not a mapping. Run and flutter case files alike. The default
run fuzzes 1,200 files in seconds (the acceptance asks for at least 1,000); the slow variant
20,000. Counts by kind and outcome are printed (``pytest -s``).
"""

from __future__ import annotations

import copy
import math
import os
import tempfile
import warnings
from collections import Counter
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerotsd.io.case import CaseError, load_case
from aerotsd.io.flutter_case import load_flutter_case

RUN_CASE = dict(
    name="t", flow=dict(mach=0.5, alpha_deg=1.0),
    geometry=dict(planform=dict(root_chord=1.0, tip_chord=0.5, semispan=2.0, sweep_le_deg=10.0), section="NACA 0012",
                  control_surfaces=[dict(name="flap", hinge_fraction=0.75, y_start=0.2, y_end=0.8)]),
    grid=dict(n_chord=8, n_span=4, dz0=0.05, z_far=4.0),
    run=dict(kind="forced", steady=dict(max_iter=10),
             motion=dict(kind="pitch", amplitude_deg=0.5, reduced_frequency=0.2), cycles=2, steps_per_cycle=16),
    output=dict(sections=[0.2, 0.5], plots=False),
)
FLUTTER_CASE = dict(
    name="tiny", geometry=dict(planform="agard445", section="NACA 65A004"),
    grid=dict(n_chord=8, n_span=4, dz0=0.06, x_upstream=4, x_downstream=5, z_far=4, y_outboard=1.0),
    steady=dict(max_iter=10), structure=dict(source="cupydo", structural_g=0.0, modes=[1, 2]),
    output=dict(plots=False),
    flutter=dict(points=[dict(mach=0.9, density=0.1, mass_ratio=100.0, velocity_guess=200.0)],
                 steps_per_period=8, periods=2, max_inner=2, growth=1.3, max_samples=5),
)
BASES = {"run": RUN_CASE, "flutter": FLUTTER_CASE}

DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
COUNTS: Counter = Counter()
FAILURES: list = []
NONFINITE: list = []


def _paths(d, prefix=()):
    """Every key path of the nested dict/list ``d`` (lists by index)."""
    out = []
    items = d.items() if isinstance(d, dict) else enumerate(d) if isinstance(d, list) else []
    for k, v in items:
        p = prefix + (k,)
        out.append(p)
        out += _paths(v, p)
    return out


def _get(d, path):
    for k in path:
        d = d[k]
    return d


PATHS = {k: _paths(v) for k, v in BASES.items()}
DICT_PATHS = {k: [()] + [p for p in PATHS[k] if isinstance(_get(v, p), dict)] for k, v in BASES.items()}
NUM_PATHS = {k: [p for p in PATHS[k] if isinstance(_get(v, p), (int, float)) and not isinstance(_get(v, p), bool)]
             for k, v in BASES.items()}

wrong_values = st.one_of(
    st.text(max_size=12), st.none(), st.booleans(), st.lists(st.integers(-5, 5), max_size=3),
    st.dictionaries(st.text("abcxyz", min_size=1, max_size=4), st.integers(), max_size=2),
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**30, 10**30),
)
out_of_range = st.sampled_from([-1.0, 0.0, -0.0, 1e-300, 1e6, -1e6, 1e300, math.inf, -math.inf, math.nan, 10**12, -3])
yaml_noise = st.text(alphabet=":[]{}\t&*!|>'\"%@`,-#\n ?", min_size=1, max_size=4)


@st.composite
def damaged_case(draw):
    """(schema, kind, changed key path or None, file bytes)."""
    schema = draw(st.sampled_from(sorted(BASES)))
    d = copy.deepcopy(BASES[schema])
    kind = draw(st.sampled_from(["wrong_type", "out_of_range", "missing_key", "unknown_key", "broken_yaml",
                                 "binary_garbage", "not_a_mapping", "several"]))
    path = None
    if kind == "wrong_type":
        path = draw(st.sampled_from(PATHS[schema]))
        _get(d, path[:-1])[path[-1]] = draw(wrong_values)
    elif kind == "out_of_range":
        path = draw(st.sampled_from(NUM_PATHS[schema]))
        _get(d, path[:-1])[path[-1]] = draw(out_of_range)
    elif kind == "missing_key":
        path = draw(st.sampled_from(PATHS[schema]))
        parent = _get(d, path[:-1])
        del parent[path[-1]]
    elif kind == "unknown_key":
        at = draw(st.sampled_from(DICT_PATHS[schema]))
        parent = _get(d, at)
        key = draw(st.text("abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=10).filter(lambda k: k not in parent))
        parent[key] = draw(wrong_values)
        path = at + (key,)
    elif kind == "several":
        for _ in range(draw(st.integers(2, 4))):
            p = draw(st.sampled_from(_paths(d) or [("name",)]))
            try:
                _get(d, p[:-1])[p[-1]] = draw(st.one_of(wrong_values, out_of_range))
            except (KeyError, IndexError, TypeError):
                pass
    if kind == "binary_garbage":
        data = draw(st.binary(min_size=1, max_size=300))
    elif kind == "not_a_mapping":
        data = yaml.dump(Dumper=DUMPER, data=draw(st.one_of(st.lists(st.integers(), max_size=3), st.text(max_size=10),
                                             st.integers(), st.none()))).encode()
    else:
        text = yaml.dump(d, Dumper=DUMPER, sort_keys=False)
        if kind == "broken_yaml":
            cut = draw(st.integers(0, len(text)))
            if draw(st.booleans()):
                text = text[:cut] + draw(yaml_noise) + text[cut:]
            else:
                text = text[:cut]
        data = text.encode()
    return schema, kind, path, data


def _names_field(msg: str, path) -> bool:
    """The message names the changed key: a line ``  a.b.c: ...`` whose dotted field is a prefix of
    the changed path or has it as a prefix (a union reports the branch's own fields)."""
    want = ".".join(str(p) for p in path if not isinstance(p, int))
    for line in msg.splitlines():
        field = line.strip().split(":", 1)[0]
        if field and (want.startswith(field) or field.startswith(want) or want.split(".")[-1] in line):
            return True
    return False


def _set_up(schema, case, base):
    """Everything before the first iteration (geometry, grid, solver, surface condition)."""
    from aerotsd.run import prepare

    if schema == "flutter":
        pts = case.resolved_points()
        case = case.steady_case(pts[0].mach)
    g = case.grid
    if g.n_chord * g.n_span > 400:          # set up small grids only (a mutated n_chord of 1000 is valid)
        return
    prepare(case, base)


def _check(item, folder: Path):
    schema, kind, path, data = item
    f = folder / "case.yaml"
    f.write_bytes(data)
    loader = load_case if schema == "run" else load_flutter_case
    try:
        case, base = loader(f)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            _set_up(schema, case, base)
    except ValueError as exc:           # CaseError, GeometryError, GridError, StructureError
        msg = str(exc)
        COUNTS[(kind, type(exc).__name__)] += 1
        assert msg and "Traceback" not in msg, (kind, path, msg)
        if path is not None and isinstance(exc, CaseError) and kind != "several":
            assert _names_field(msg, path), (kind, path, msg)
        return
    except Exception as exc:            # noqa: BLE001 -- counted and reported as a failure
        COUNTS[(kind, "OTHER " + type(exc).__name__)] += 1
        FAILURES.append((kind, path, data[:200], repr(exc)))
        raise
    if any(issubclass(w.category, RuntimeWarning) for w in caught):
        # accepted, but the set-up divided by zero (a grid with coincident faces): reported
        COUNTS[(kind, "accepted, non-finite")] += 1
        NONFINITE.append((kind, path, _get_or_none(_load(data), path)))
        return
    COUNTS[(kind, "accepted")] += 1


def _load(data):
    try:
        return yaml.load(data, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError:
        return None


def _get_or_none(d, path):
    try:
        return _get(d, path) if path else None
    except (KeyError, IndexError, TypeError):
        return None


def _fuzz(n: int):
    COUNTS.clear()
    FAILURES.clear()
    NONFINITE.clear()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)

        @settings(max_examples=n, deadline=None, database=None, derandomize=bool(os.environ.get("CI")),
                  suppress_health_check=list(HealthCheck))
        @given(damaged_case())
        def one(item):
            _check(item, folder)

        one()
    total = sum(COUNTS.values())
    print(f"\ncase-file fuzzing: {total} files")
    for (kind, outcome), c in sorted(COUNTS.items()):
        print(f"  {kind:15s} {outcome:22s} {c:6d}")
    for kind, path, value in NONFINITE[:20]:
        print(f"  accepted with a non-finite set-up: {kind} {'.'.join(map(str, path or ()))} = {value!r}")
    return total


def test_fuzzed_case_files_give_clear_errors():
    """>= 1,000 damaged files; each a clear ValueError naming the field, or a valid case that sets up
    without dividing by zero."""
    total = _fuzz(1200)
    assert not FAILURES, FAILURES[:3]
    assert not NONFINITE, NONFINITE[:3]     # nothing accepted that then divides by zero
    assert total >= 1000
    kinds = {k for k, _ in COUNTS}
    assert kinds >= {"wrong_type", "out_of_range", "missing_key", "unknown_key", "broken_yaml", "binary_garbage"}
    rejected = sum(c for (k, o), c in COUNTS.items() if o != "accepted")
    assert rejected > total // 2        # the damage is mostly caught (a string "1.5" for a float is fine)


@pytest.mark.slow
def test_fuzzed_case_files_many():
    total = _fuzz(20000)
    assert not FAILURES, FAILURES[:3]
    assert total >= 20000 * 0.99
