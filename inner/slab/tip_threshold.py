"""The slab FE's own threshold strain per tip mesh: ``inner/data/slab_tip_thresholds.json``.

Scaling: strains nominal.

Notes
-----
The crease tip of a slab cell is resolved by a graded fan (:mod:`inner.slab.mesh`); its
discretisation gives the FE threshold ``eps_c_fe`` an error of a few ``1e-6`` against the inner
``eps_c``, and a single branch cannot tell that error from ``alpha`` and the next-order cubic
(docs/next_order.md, "The tip offset"). Every one-face supported cell with ``L = 2`` or
``L/2 > 1.5`` has the same mesh about its top crease (the isosceles fan with legs 1), so it
has the same ``eps_c_fe``; ``validation/next_order_fe.py --write-tip-thresholds`` fits it
jointly over the stored branches of that family and writes this file (with provenance), and
:func:`sulcasym.fe.fits.simulation_keys` uses it for one run's fits. A family is keyed by
its mesh: ``unit-fan n_seg=8 r_min=1e-05 aspect=1``.

Integrity: :func:`write` is atomic (:func:`inner.cache.write_text_atomic`); :func:`load`
checks every field and names the file and the field of the first one that fails.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from outer.errors import ParameterError, SulcasymError

__all__ = ["FILE", "default_path", "family", "load", "validate", "write", "lookup"]

FILE = "slab_tip_thresholds.json"


def default_path() -> Path:
    """The packaged data file."""
    return Path(str(resources.files("inner") / "data" / FILE))


def family_name(n_seg: int, r_min: float, aspect: float) -> str:
    """The key of the unit-fan family with this fine mesh."""
    return f"unit-fan n_seg={n_seg} r_min={r_min:g} aspect={aspect:g}"


def family(spec) -> str | None:
    """The tip-mesh family of a :class:`inner.slab.simulation.SimulationSpec`, or ``None`` when
    its top crease does not sit in the unit fan of a one-face supported cell (other fans, a
    bottom crease, bending regularisation or a substrate change the tip's discretisation). The
    unit fan: ``L = 2``, ``L/2 > 1.5``, or a fine mesh with ``fan="unit"`` and ``L/2 >= 1``."""
    if spec.support not in ("sliding", "bonded") or spec.faces != "one" or spec.substrate is not None:
        return None
    m = spec.fine_mesh()
    if spec.l_r != 0.0 or not m.unit_fan:
        return None
    return family_name(m.n_seg, m.r_min, m.aspect)


def _fail(path, msg):
    raise ParameterError(f"tip-threshold file {path}: {msg}", parameter="tip_thresholds")


def validate(data, path) -> dict:
    """``data`` checked: ``families`` maps a family name to ``eps_c_fe`` (a strain in (0.3,
    0.4) within 2e-5 of the ``eps_c_inner`` it was fitted against: the tip's error is a few
    1e-6), its ``spread`` ``[lo, hi]`` around it (narrower than 1e-5), ``n_branches >= 2``
    (the length of ``branches`` when listed); ``provenance`` is an object with ``command``,
    ``version`` and ``date``."""
    if not isinstance(data, dict):
        _fail(path, f"the file must hold a JSON object, got {type(data).__name__}")
    prov = data.get("provenance")
    if not isinstance(prov, dict) or not all(isinstance(prov.get(k), str) for k in ("command", "version", "date")):
        _fail(path, "field 'provenance' must be an object with the strings command, version and date")
    fams = data.get("families")
    if not isinstance(fams, dict) or not fams:
        _fail(path, "field 'families' must be a non-empty object")
    for name, f in fams.items():
        if not isinstance(f, dict):
            _fail(path, f"family {name!r} must be an object")
        e, s, n = f.get("eps_c_fe"), f.get("spread"), f.get("n_branches")
        if not (isinstance(e, (int, float)) and not isinstance(e, bool) and 0.3 < e < 0.4):
            _fail(path, f"family {name!r}: eps_c_fe = {e!r} must be a strain in (0.3, 0.4)")
        ei = f.get("eps_c_inner")
        if not (isinstance(ei, (int, float)) and not isinstance(ei, bool) and abs(e - ei) < 2e-5):
            _fail(path, f"family {name!r}: eps_c_inner = {ei!r} must be a strain within 2e-5 of eps_c_fe")
        if not (isinstance(s, list) and len(s) == 2 and all(isinstance(x, (int, float)) for x in s)
                and s[0] <= e <= s[1] and s[1] - s[0] < 1e-5):
            _fail(path, f"family {name!r}: spread = {s!r} must be [lo, hi] around eps_c_fe, narrower than 1e-5")
        if not (isinstance(n, int) and not isinstance(n, bool) and n >= 2):
            _fail(path, f"family {name!r}: n_branches = {n!r} must be an integer >= 2")
        if "branches" in f and (not isinstance(f["branches"], list) or len(f["branches"]) != n):
            _fail(path, f"family {name!r}: branches must list the n_branches = {n} branches")
    return data


def load(path=None) -> dict:
    """Read and validate a tip-threshold file (default: the packaged one). Raises
    :class:`SulcasymError` if it is missing or unreadable, :class:`ParameterError` if invalid."""
    p = Path(path) if path is not None else default_path()
    if not p.is_file():
        raise SulcasymError(f"no tip-threshold file at {p}; write it with "
                            "`python validation/next_order_fe.py STORE --write-tip-thresholds FILE`")
    try:
        data = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise SulcasymError(f"tip-threshold file {p} cannot be read: {exc}") from None
    except json.JSONDecodeError as exc:
        _fail(p, f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})")
    return validate(data, p)


def write(data: dict, path) -> Path:
    """Validate and write ``data`` atomically."""
    from inner.cache import write_text_atomic

    validate(data, path)
    return write_text_atomic(path, json.dumps(data, indent=1) + "\n")


def lookup(spec, path=None) -> tuple[dict | None, str]:
    """``(entry, note)``: the family entry of ``spec`` from the file, or ``None`` and why not."""
    name = family(spec)
    if name is None:
        return None, ("the tip mesh of this cell is not a pooled family: the unit fan of a one-face sliding or "
                      "bonded cell with L = 2 or L/2 > 1.5, no bending regularisation, no substrate "
                      "(docs/next_order.md, 'The tip offset'; 1 < L/2 <= 1.5: SlabMeshSpec(fan='unit'))")
    try:
        data = load(path)
    except SulcasymError as exc:
        return None, str(exc)
    entry = data["families"].get(name)
    if entry is None:
        return None, f"no stored FE threshold for the tip mesh {name!r}"
    return dict(entry, family=name, provenance=data["provenance"]), ""
