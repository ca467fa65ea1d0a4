"""Cached inner constants with provenance: ``inner/data/inner_constants.json``.

:func:`recompute` runs :func:`inner.compute.compute_inner_constants` (``quick``: two coarse
meshes, about a minute; full: three meshes, several minutes on 2 cores) and writes the JSON;
:func:`load` reads the packaged file. Keys: ``eps_c``, ``eps_c_energy``, ``a``, ``b``,
``tip_pressure_log_coefficient``, ``uncertainty`` (same keys), ``provenance`` (versions, date,
settings, timings, solver), ``convergence`` (the per-mesh table).
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import platform
import subprocess
from importlib import resources
from pathlib import Path

from outer.errors import SulcasymError

from .compute import FULL, QUICK, compute_inner_constants

__all__ = ["recompute", "load", "default_path"]

log = logging.getLogger(__name__)

FILE = "inner_constants.json"


def default_path() -> Path:
    """The packaged data file."""
    return Path(str(resources.files("inner") / "data" / FILE))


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
        Output file; default: the package's data file for the full run, and
        ``inner_constants_quick.json`` in the current directory for ``quick``.
    """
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
            "reciprocity integrals against the degree +1/+2 half-space solutions"
        ),
        "settings": data.pop("settings"),
        "solver": {"linear": "PARDISO (pypardiso) with symmetric scaling, residual check, SuperLU fallback",
                   "newton_tol_res": 1e-8, "newton_tol_inc": 1e-9},
    }
    out = Path(path) if path is not None else (default_path() if not quick else Path(f"inner_constants_quick.json"))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=1, default=float) + "\n")
    log.info("wrote %s", out)
    return data


def load(path=None) -> dict:
    """Read the cached constants (default: the packaged file); raises if it does not exist."""
    p = Path(path) if path is not None else default_path()
    if not p.is_file():
        raise SulcasymError(f"no cached inner constants at {p}; run `sulcasym inner --recompute`")
    return json.loads(p.read_text())
