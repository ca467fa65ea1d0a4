"""The inner-constant cache, its one owner: ``inner/data/inner_constants.json``.

:func:`recompute` runs :func:`inner.sulcus.inner_constants.compute_inner_constants` (``quick``: two coarse
meshes, about a minute and a half; full: three meshes and the far-field discs, six to ten minutes) and writes the JSON;
:func:`load` reads a cache file and validates it against :data:`SCHEMA`. Keys: ``eps_c``,
``eps_c_energy``, ``a``, ``b``, ``tip_pressure_log_coefficient``, ``kappa3`` and ``lambda4``
(the crease's constants of the ``h**4`` and ``h**5`` terms, :mod:`inner.sulcus.higher_order_constants`;
a file without them is valid and leaves those terms unknown), ``uncertainty`` (same keys),
``provenance`` (versions, date, settings, timings, solver), ``convergence`` (the per-mesh
table), ``far_field_response`` (the degree-3 and degree-4 runs behind ``kappa3``, ``lambda4``). Scaling: strains nominal; ``a``, ``b`` normalised by the tip depth.

Integrity: :func:`write` is atomic (a temporary file in the same folder, flushed and
``fsync``-ed, then ``os.replace``), so a reader sees the old file or the new one, never a
half-written one, and a write killed half-way leaves the old cache intact. :func:`load`
checks every field's type and range (:mod:`outer.validate`; a bool or the string ``"0.35"`` is
not a number), refuses unknown and repeated fields, and names the file and the field of the
first one that fails.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import os
import platform
import subprocess
import tempfile
from importlib import resources
from pathlib import Path

from outer.errors import ParameterError, SulcasymError
from outer.validate import (check_dipole, check_estimates, check_output_file, check_path, check_real,
                            check_strain)

__all__ = ["recompute", "load", "validate", "write", "write_text_atomic", "default_path", "output_path", "SCHEMA"]

log = logging.getLogger(__name__)

FILE = "inner_constants.json"


def default_path() -> Path:
    """The packaged data file (the only place the cache's location is written)."""
    return Path(str(resources.files("inner") / "data" / FILE))


def _optional_real(lo: float, hi: float, reason: str):
    def check(v, name):
        return float("nan") if v is None else check_real(v, name, lo=lo, hi=hi, reason=reason,
                                                         allow_nan=True)
    return check


def _object(v, name):
    if not isinstance(v, dict):
        raise ParameterError(f"{name} must be an object, got {type(v).__name__}", parameter=name)
    return v


def _table(v, name):
    if not isinstance(v, list):
        raise ParameterError(f"{name} must be a list, got {type(v).__name__}", parameter=name)
    return v


# field -> (required, checker(value, name) -> value)
SCHEMA = {
    "eps_c": (True, lambda v, n: check_strain(v, n)),
    "a": (True, lambda v, n: check_dipole(v, n)),
    "b": (False, _optional_real(-100.0, 100.0, "a quadrupole strength of order one")),
    "eps_c_energy": (False, lambda v, n: float("nan") if v is None else check_strain(v, n)),
    "tip_pressure_log_coefficient": (False, _optional_real(-100.0, 100.0, "the local solution has -3/2")),
    "kappa3": (False, _optional_real(-100.0, 100.0, "the h^4 term's crease constant, of order one")),
    "lambda4": (False, _optional_real(-1000.0, 1000.0, "the h^5 term's crease constant, of order ten")),
    "far_field_response": (False, _object),
    "uncertainty": (False, check_estimates),
    "provenance": (False, _object),
    "convergence": (False, _table),
}


def validate(data, path) -> dict:
    """``data`` (a parsed cache) checked against :data:`SCHEMA`; the message of a failure
    names the file and the field."""
    if not isinstance(data, dict):
        raise ParameterError(f"inner-constant cache {path}: the file must hold a JSON object, got "
                             f"{type(data).__name__}", parameter="constants")
    unknown = sorted(set(data) - set(SCHEMA), key=str)
    if unknown:
        raise ParameterError(f"inner-constant cache {path}: unknown field {unknown[0]!r} (the "
                             f"fields are {', '.join(SCHEMA)})", parameter="constants")
    out = dict(data)
    for key, (required, check) in SCHEMA.items():
        if key not in data:
            if required:
                raise ParameterError(f"inner-constant cache {path}: required field {key!r} is "
                                     "missing", parameter="constants")
            continue
        try:
            out[key] = check(data[key], key)
        except ParameterError as exc:
            raise ParameterError(f"inner-constant cache {path}: field {exc}",
                                 parameter="constants") from None
    return out


def _no_duplicates(path):
    """A ``json.loads`` hook that refuses a field given twice (JSON keeps the last silently)."""
    def hook(pairs):
        seen = set()
        for k, _ in pairs:
            if k in seen:
                raise ParameterError(f"inner-constant cache {path}: field {k!r} is given twice",
                                     parameter="constants")
            seen.add(k)
        return dict(pairs)
    return hook


def load(path=None) -> dict:
    """Read and validate a cache file (default: the packaged one).

    Raises
    ------
    SulcasymError
        The package's file does not exist (run ``sulcasym inner --recompute``), or a file
        cannot be read.
    ParameterError
        ``path`` is not a path or names no file; the file is not JSON, or a field is missing,
        unknown, given twice, of the wrong type or out of range.
    """
    p = check_path(path, "path") if path is not None else default_path()
    if not p.is_file():
        what = "is a folder" if p.is_dir() else "does not exist"
        if path is None:  # the installation lacks its data file
            raise SulcasymError(f"no cached inner constants at {p}; run `sulcasym inner --recompute`")
        raise ParameterError(f"constants = {str(path)!r}: no cached inner constants there (the "
                             f"file {what}); run `sulcasym inner --recompute --out FILE` to make "
                             "one", parameter="constants")
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        if path is None:
            raise SulcasymError(f"inner-constant cache {p} cannot be read: {exc}") from None
        raise ParameterError(f"inner-constant cache {p} cannot be read ({type(exc).__name__}: "
                             f"{exc}); give a JSON file written by `sulcasym inner --recompute "
                             "--out FILE`", parameter="constants") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates(p))
    except json.JSONDecodeError as exc:
        raise ParameterError(f"inner-constant cache {p} is not valid JSON (line {exc.lineno}, "
                             f"column {exc.colno}: {exc.msg}); rewrite it with `sulcasym inner "
                             "--recompute`", parameter="constants") from None
    return validate(data, p)


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically: a temporary file in the same folder, flushed
    and ``fsync``-ed, then ``os.replace``-d over ``path`` (a reader sees the old file or the
    new one; an interrupted write leaves the old one and no temporary file). The file gets
    the old file's permissions, or the default ones (``0o666`` less the umask)."""
    out = Path(path)
    try:
        mode = out.stat().st_mode & 0o777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, out)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:  # make the rename itself durable (POSIX); not possible everywhere
        dfd = os.open(out.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass
    return out


def write(data: dict, path) -> Path:
    """Write ``data`` as JSON to ``path`` atomically (:func:`write_text_atomic`)."""
    return write_text_atomic(path, json.dumps(data, indent=1, default=float) + "\n")


def output_path(quick: bool = False, path=None) -> Path:
    """Where :func:`recompute` writes: ``path``; by default the package cache for the full
    run and, for ``quick``, a new file in the system's temporary folder (a coarse run must
    not replace the package's constants)."""
    if path is not None:
        return Path(path)
    if not quick:
        return default_path()
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%S")
    return Path(tempfile.gettempdir()) / f"sulcasym_inner_constants_quick_{stamp}_{os.getpid()}.json"


def _versions() -> dict:
    import numpy
    import scipy
    import skfem

    v = {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
         "scikit-fem": getattr(skfem, "__version__", "?")}
    try:
        import pypardiso  # noqa: F401
        from importlib.metadata import version

        v["pypardiso"] = version("pypardiso")
    except Exception:  # noqa: BLE001
        v["pypardiso"] = None
    try:
        from importlib.metadata import version

        v["sulcasym"] = version("sulcasym")
    except Exception:  # noqa: BLE001
        v["sulcasym"] = None
    try:
        v["git_commit"] = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                         cwd=Path(__file__).parent, timeout=10).stdout.strip() or None
    except Exception:  # noqa: BLE001
        v["git_commit"] = None
    return v


def recompute(quick: bool = False, path=None) -> dict:
    """Recompute the inner constants and write them (with provenance) to ``path``.

    Parameters
    ----------
    quick
        Coarse meshes (the test suite's check); otherwise the full mesh sequence.
    path
        Output file; default :func:`output_path` (the package's data file for the full run,
        a temporary file for ``quick``). It is checked before the computation.
    """
    from .sulcus.inner_constants import FULL, QUICK, compute_inner_constants  # heavy: only when recomputing

    out = check_output_file(output_path(quick, path), "out", suffixes={"json"})
    settings = QUICK if quick else FULL
    started = _dt.datetime.now(_dt.timezone.utc)
    log.info("recomputing inner constants (%s mode)", "quick" if quick else "full")
    data = compute_inner_constants(settings)
    data["provenance"] = {
        "mode": "quick" if quick else "full",
        "date": started.isoformat(timespec="seconds"),
        "seconds": data.pop("seconds"),
        "versions": _versions(),
        "machine": platform.platform(),
        "method": (
            "Q2/P1disc mixed u-p FE, quarter disc R=1 with x = A(eps) X on |X| = R, mirror X1 = 0, "
            "frictionless active-set contact of the surface with the mirror, damped pseudo-time "
            "nucleation, tip-depth controlled bordered Newton; eps_c from h^2-linear fit of the "
            "branch (value) and from the zero of the excess energy (eps_c_energy); a, b from "
            "reciprocity integrals against the degree +1/+2 half-space solutions; kappa3, lambda4 from the "
            "odd threshold shift in degree-3 (arc clamped) and degree-4 (arc transparent to the dipole) far "
            "fields in the unit disc, the disc's own terms removed"
        ),
        "settings": data.pop("settings"),
        "solver": {"linear": "PARDISO (pypardiso) with symmetric scaling, residual check, SuperLU fallback",
                   "newton_tol_res": 1e-8, "newton_tol_inc": 1e-9},
    }
    validate(data, "(recomputed)")  # never write constants the loader would refuse
    write(data, out)
    log.info("wrote %s", out)
    return data
