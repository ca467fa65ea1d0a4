"""One validation layer for the scalar parameters of every public entry point.

Scaling: lengths by the reference slab thickness; strains nominal; ``a``, ``b`` normalised by
the crease-tip depth (``h = 1``).

Every checker takes the value and its name, returns the value as a Python ``float`` (or
``int``), and raises :class:`outer.errors.ParameterError` with one sentence naming the
parameter, the valid range and why. The same checkers serve the library API, the loader of the
inner-constant cache (:mod:`inner.cache`) and the CLI (``argparse`` types), so the three never
disagree on what is valid.

Ranges and their reasons
------------------------
``L`` (period): ``L_MIN <= L <= L_MAX`` = ``1e-3 <= L <= 1e3``. Above ``1e3`` the longest
harmonic's flexural determinant of an unsupported slab (Euler strain ``pi**2 / (3 L**2) <
3e-6``) is lost in round-off (measured: sign errors at ``L = 1e4``), the flat-stability check
costs ``O(L)`` harmonics, and ``alpha`` has reached its isolated limit (sliding slab: 2.4956 at
``L = 1e3``, 2.496 at ``L = inf``). Below ``1e-3`` the slab is a half-space on the scale of the
period (``alpha ~ L**2`` to 12 digits from ``L = 0.1`` down), and the mode search meets
wavenumbers ``k > 6e3`` whose thresholds are within round-off of Biot's.

``eps`` (strain): ``0 < eps < eps_B`` (Biot's threshold), where the flat reference state is
stable for the half-space.

``a`` (dipole): ``A_MIN <= a <= A_MAX`` = ``-10 <= a <= -0.1``. The dipole must be negative: a
sulcus relieves the compression, its energy falls with strain (``d Delta E / d eps = -k h**2``,
``k > 0``, :func:`inner.multipole.dipole_from_energy_slope`), which in the reciprocity
normalisation is a negative dipole; ``a >= 0`` would be a crease that stiffens the slab, and
``alpha ~ 1 / a`` changes sign with it (a positive ``a`` makes every pattern "subcritical").
Its size is of order one (this package computes -1.058); outside two decades about that the
number is a unit or normalisation error, not a sulcus.

``R`` (modulus ratio of a substrate to its film): ``R_MIN <= R <= R_MAX`` = ``1e-6 <= R <=
1e4``. Below ``1e-6`` the film is a free plate to better than ``1e-4`` in strain (it wrinkles at
``eps ~ (3 R)**(2/3) / 4 < 5.2e-5`` with periods ``> 430``, and at ``R = 1e-9`` the mode
determinant is lost in round-off); above ``1e4`` the substrate is rigid to ``1e-4``.

``D`` (depth of a substrate layer on a rigid base, in film thicknesses): ``D_MIN <= D <= D_MAX``
= ``1e-3 <= D <= 1e3``. A thinner layer needs ``O(1/D)`` harmonics (its cost grows without
bound: ``D = 1e-9`` exhausts the memory) and is the bonded slab to ``O(D)``; at ``D >= 10`` the
crease's ``alpha`` already equals the half-space's to 1e-10 (give no depth for a half-space).
"""

from __future__ import annotations

import math
import numbers
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .errors import ParameterError

__all__ = ["L_MIN", "L_MAX", "A_MIN", "A_MAX", "check_real", "check_int", "check_period",
           "check_strain", "check_dipole", "check_periods", "check_choice", "check_output_file",
           "check_output_dir", "SIM_L_MIN", "SIM_L_MAX", "L_R_MAX", "check_simulation_period",
           "check_bending_length", "R_MIN", "R_MAX", "D_MIN", "D_MAX", "check_modulus_ratio",
           "check_substrate_depth", "check_flag", "check_text", "check_instance", "check_callable",
           "check_path", "check_sequence", "check_estimates", "check_tip_depth", "check_tip_element",
           "check_segments", "TIP_R_MIN", "TIP_R_MAX"]

L_MIN, L_MAX = 1e-3, 1e3
A_MIN, A_MAX = -10.0, -0.1
# Slab FE (`sulcasym simulate`): the cell's mesh and nucleation schedule are exercised for
# 0.5 <= L <= 8 (docs/slab_simulations.md); up to 16 the cost is at most about twice L = 8's.
SIM_L_MIN, SIM_L_MAX = 0.5, 16.0
# The bending length must stay below the smallest fitted tip depth (h >= 0.005 full, 0.012
# quick): a fold rounded on a larger scale than h is no longer a crease.
L_R_MAX = 0.005

R_MIN, R_MAX = 1e-6, 1e4
D_MIN, D_MAX = 1e-3, 1e3
# Smallest element of a slab cell's graded mesh (`r_min`): 1e-5 at full resolution, 1e-4 quick
# (the fitted depths keep h >~ 100 r_min); below 1e-8 the rings only add cost, above 0.1 no
# crease tip is resolved.
TIP_R_MIN, TIP_R_MAX = 1e-8, 0.1

PERIOD_REASON = ("in slab thicknesses; above 1e3 the longest harmonic's flexural threshold is "
                 "lost in round-off, below 1e-3 the slab is a half-space on the period's scale")
DIPOLE_REASON = ("the dipole must be negative (a sulcus relieves the compression: its energy "
                 "falls with strain) and of order one (computed: -1.058)")


def _unwrap(value):
    """A 0-d NumPy array of a real or integer dtype as its Python scalar (NumPy bools stay
    rejected)."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        return value.item()
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def _fmt(x: float) -> str:
    return f"{x:g}"


def check_real(value, name: str, *, lo: float | None = None, hi: float | None = None,
               lo_open: bool = False, hi_open: bool = False, reason: str = "",
               allow_nan: bool = False, allow_inf: bool = False) -> float:
    """A real number (no bool, no string), finite, within ``[lo, hi]`` (open ends on request).

    Parameters
    ----------
    value
        The candidate: an ``int``, ``float`` or NumPy real scalar.
    name
        Its name in the message.
    lo, hi
        Bounds (``None``: unbounded).
    lo_open, hi_open
        Exclude the bound itself.
    reason
        Appended to the message (why the range is what it is).
    allow_nan, allow_inf
        Accept NaN (returned unchanged, e.g. "not computed") or an infinite value outside
        the range check.

    Returns
    -------
    float
    """
    why = f" ({reason})" if reason else ""
    value = _unwrap(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name} must be a real number, got {value!r} "
                             f"({type(value).__name__})", parameter=name)
    x = float(value)
    if math.isnan(x):
        if allow_nan:
            return x
        raise ParameterError(f"{name} = nan is not a number", parameter=name)
    if math.isinf(x) and allow_inf:
        return x
    rng = _range_text(name, lo, hi, lo_open, hi_open)
    bad = (not math.isfinite(x)
           or (lo is not None and (x < lo or (lo_open and x == lo)))
           or (hi is not None and (x > hi or (hi_open and x == hi))))
    if bad:
        raise ParameterError(f"{name} = {value!r} is outside the valid range {rng}{why}",
                             parameter=name)
    return x


def _range_text(name, lo, hi, lo_open, hi_open) -> str:
    left = "" if lo is None else f"{_fmt(lo)} {'<' if lo_open else '<='} "
    right = "" if hi is None else f" {'<' if hi_open else '<='} {_fmt(hi)}"
    if lo is None and hi is None:
        return "(finite)"
    return f"{left}{name}{right}"


def check_int(value, name: str, *, lo: int | None = None, hi: int | None = None,
              reason: str = "") -> int:
    """An integer count (no bool, no float, no string) within ``[lo, hi]``."""
    why = f" ({reason})" if reason else ""
    value = _unwrap(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterError(f"{name} must be an integer, got {value!r} "
                             f"({type(value).__name__})", parameter=name)
    n = int(value)
    if (lo is not None and n < lo) or (hi is not None and n > hi):
        raise ParameterError(f"{name} = {n} is outside the valid range "
                             f"{_range_text(name, lo, hi, False, False)}{why}", parameter=name)
    return n


def check_period(L, name: str = "L", *, allow_inf: bool = False) -> float:
    """A reference period ``L_MIN <= L <= L_MAX`` (``inf`` too when ``allow_inf``: an
    isolated source)."""
    if allow_inf and isinstance(L, numbers.Real) and not isinstance(L, bool) and L == math.inf:
        return math.inf
    return check_real(L, name, lo=L_MIN, hi=L_MAX, reason=PERIOD_REASON)


def check_periods(Ls, name: str = "Ls") -> list[float]:
    """A non-empty sequence of periods (:func:`check_sequence`), each :func:`check_period`."""
    return list(check_sequence(Ls, name, check_period, what="periods"))


def check_strain(eps, name: str = "eps", *, allow_beyond_biot: bool = False) -> float:
    """A nominal compressive strain ``0 < eps < eps_B`` (``< 1`` when ``allow_beyond_biot``)."""
    from .biot import eps_biot

    if allow_beyond_biot:
        return check_real(eps, name, lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                          reason="a compression below total collapse")
    return check_real(eps, name, lo=0.0, hi=eps_biot(), lo_open=True, hi_open=True,
                      reason="Biot's threshold eps_B bounds the stable flat state")


def check_dipole(a, name: str = "a") -> float:
    """The dipole strength ``A_MIN <= a <= A_MAX`` (negative, of order one: see the module)."""
    return check_real(a, name, lo=A_MIN, hi=A_MAX, reason=DIPOLE_REASON)


def check_simulation_period(L, name: str = "L") -> float:
    """A period the slab FE simulates: ``SIM_L_MIN <= L <= SIM_L_MAX`` = ``0.5 <= L <= 16``."""
    return check_real(L, name, lo=SIM_L_MIN, hi=SIM_L_MAX,
                      reason="the slab cell's mesh and nucleation are exercised for 0.5 <= L <= 8")


def check_bending_length(l_r, name: str = "l_r") -> float:
    """The surface bending length ``0 <= l_r <= L_R_MAX = 0.005`` (0: no bending energy)."""
    return check_real(l_r, name, lo=0.0, hi=L_R_MAX,
                      reason="below the smallest tip depth of the fit, h = 0.005")


def check_tip_depth(h, name: str = "h") -> float:
    """A crease-tip (or trough) depth of the slab FE, ``0 < h <= 1`` slab thicknesses."""
    return check_real(h, name, lo=0.0, hi=1.0, lo_open=True, reason="a depth within the slab")


def check_tip_element(r, name: str = "r_min") -> float:
    """The smallest element of a slab cell's mesh, ``TIP_R_MIN <= r <= TIP_R_MAX`` = ``1e-8 <= r
    <= 0.1`` slab thicknesses (full resolution 1e-5, quick 1e-4)."""
    return check_real(r, name, lo=TIP_R_MIN, hi=TIP_R_MAX,
                      reason="the smallest element, in slab thicknesses (full 1e-5, quick 1e-4)")


def check_segments(n, name: str = "n_seg") -> int:
    """Angular segments of a slab cell's graded mesh: even, ``2 <= n <= 256`` (the mirror
    cell halves them)."""
    n = check_int(n, name, lo=2, hi=256, reason="angular segments of the graded mesh")
    if n % 2:
        raise ParameterError(f"{name} = {n} must be even (the mirror cell halves it)", parameter=name)
    return n


def check_modulus_ratio(R, name: str = "substrate_modulus") -> float:
    """The modulus ratio ``R = mu_substrate / mu_film``, ``R_MIN <= R <= R_MAX`` (see the module)."""
    return check_real(R, name, lo=R_MIN, hi=R_MAX,
                      reason="below 1e-6 the film is a free plate, above 1e4 the substrate is rigid, "
                             "both to round-off")


def check_substrate_depth(D, name: str = "substrate_depth") -> float:
    """The depth ``D_MIN <= D <= D_MAX`` of a substrate layer on a rigid base (see the module)."""
    return check_real(D, name, lo=D_MIN, hi=D_MAX,
                      reason="a thinner layer is the bonded slab and costs O(1/D) harmonics; from "
                             "D = 10 on it is a half-space to 1e-10 (give no depth for one)")


def check_choice(value, name: str, choices) -> str:
    """One of ``choices`` (strings), exactly; returned as a plain ``str`` (a NumPy string too)."""
    if not isinstance(value, str) or value not in choices:
        raise ParameterError(f"{name} = {value!r} is not one of {', '.join(choices)}",
                             parameter=name)
    return str(value)


def check_flag(value, name: str) -> bool:
    """A switch: ``True`` or ``False`` (a NumPy bool too), not a number or a string that a
    truth test would read as one."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(f"{name} must be True or False, got {value!r} ({type(value).__name__})",
                             parameter=name)
    return bool(value)


def check_text(value, name: str) -> str:
    """A string (a NumPy string too), returned as a plain ``str``."""
    if not isinstance(value, str):
        raise ParameterError(f"{name} must be a string, got {value!r} ({type(value).__name__})",
                             parameter=name)
    return str(value)


def check_instance(value, name: str, cls: type, what: str | None = None):
    """An instance of ``cls`` (``what`` names it in the message; default the class name)."""
    if not isinstance(value, cls):
        raise ParameterError(f"{name} must be {what or 'a ' + cls.__name__}, got "
                             f"{type(value).__name__}", parameter=name)
    return value


def check_callable(value, name: str):
    """``None`` or a callable (a progress or result callback), checked before the work that
    would call it."""
    if value is not None and not callable(value):
        raise ParameterError(f"{name} must be a function (or None), got {type(value).__name__}",
                             parameter=name)
    return value


def check_path(value, name: str) -> Path:
    """A file system path: a string or an ``os.PathLike`` (not bytes, not a number)."""
    if not isinstance(value, (str, os.PathLike)) or isinstance(os.fspath(value), bytes):
        raise ParameterError(f"{name} must be a path (a string), got {value!r} "
                             f"({type(value).__name__})", parameter=name)
    if "\x00" in os.fspath(value):
        raise ParameterError(f"{name} = {os.fspath(value)!r} contains a NUL character, which no "
                             "file name can", parameter=name)
    return Path(value)


def check_sequence(values, name: str, check=None, *, length: int | None = None,
                   empty_ok: bool = False, what: str = "values") -> tuple:
    """A list, tuple or 1-d NumPy array (not a string, set, mapping, scalar or 0-d array:
    those have no order or are no sequence), each element ``check(element, f"{name}[i]")``.

    Parameters
    ----------
    values
        The candidate.
    name
        Its name in the message and ``ParameterError.parameter`` (also for an element's
        failure, whose message names the element, ``name[i]``).
    check
        The checker of one element (``None``: elements unchecked).
    length
        The exact number of elements, if fixed (a pair: 2).
    empty_ok
        Accept an empty sequence.
    what
        What the elements are, for the message.

    Returns
    -------
    tuple
        The checked elements.
    """
    ok = (isinstance(values, np.ndarray) and values.ndim == 1) or (
        isinstance(values, Sequence) and not isinstance(values, (str, bytes, bytearray)))
    if not ok:
        raise ParameterError(f"{name} must be a list of {what}, got {values!r} "
                             f"({type(values).__name__})", parameter=name)
    if length is not None and len(values) != length:
        raise ParameterError(f"{name} must have {length} elements, got {len(values)}: {values!r}",
                             parameter=name)
    if not len(values) and not empty_ok:
        raise ParameterError(f"{name} is empty: give at least one of the {what}", parameter=name)
    if check is None:
        return tuple(values)
    out = []
    for i, v in enumerate(values):
        try:
            out.append(check(v, f"{name}[{i}]"))
        except ParameterError as exc:
            raise ParameterError(str(exc), parameter=name) from None
    return tuple(out)


def check_estimates(values, name: str) -> dict:
    """Error estimates: a mapping of names (strings) to reals ``>= 0``, each NaN (or
    ``None``, JSON's null) when unknown; returned as a new ``dict`` of floats."""
    if not isinstance(values, dict):
        raise ParameterError(f"{name} must be an object (key: error estimate), got "
                             f"{type(values).__name__}", parameter=name)
    out = {}
    for k, x in values.items():
        if not isinstance(k, str):
            raise ParameterError(f"{name} has a key {k!r} that is not a string", parameter=name)
        out[k] = math.nan if x is None else check_real(
            x, f"{name}.{k}", lo=0.0, reason="an error estimate", allow_nan=True)
    return out


def _writable_dir(d: Path) -> bool:
    """``d`` is a folder in which a file can be created (tried: permission bits do not bind
    every user, and some file systems refuse writes whatever the bits say)."""
    if not d.is_dir():
        return False
    try:
        fd, probe = tempfile.mkstemp(dir=d, prefix=".sulcasym-write-probe-")
    except OSError:
        return False
    os.close(fd)
    os.unlink(probe)
    return True


def check_output_file(path, name: str = "out", *, suffixes=None) -> Path:
    """An output file that can be written: its folder exists and is writable, the path is not
    a folder, and (if given) its suffix is one of ``suffixes``. Checked before a computation,
    so that nothing is computed for a result that cannot be saved."""
    p = Path(path)
    if str(path) == "":
        raise ParameterError(f"{name} is empty: give a file name", parameter=name)
    if p.is_dir():
        raise ParameterError(f"{name} = {str(path)!r} is a folder; give a file name", parameter=name)
    if suffixes is not None and p.suffix.lower().lstrip(".") not in suffixes:
        raise ParameterError(f"{name} = {str(path)!r}: the file type {p.suffix or '(none)'!r} is not "
                             f"one of {', '.join('.' + x for x in sorted(suffixes))}", parameter=name)
    parent = p.parent if str(p.parent) else Path(".")
    if not _writable_dir(parent):
        why = "does not exist" if not parent.exists() else "is not a writable folder"
        raise ParameterError(f"{name} = {str(path)!r}: its folder {str(parent)!r} {why}",
                             parameter=name)
    if p.exists():
        try:
            with open(p, "a"):
                pass
        except OSError as exc:
            raise ParameterError(f"{name} = {str(path)!r} exists and cannot be written "
                                 f"({exc.strerror})", parameter=name) from None
    return p


def check_output_dir(path, name: str = "out", *, create: bool = True) -> Path:
    """An output folder: an existing writable folder, or one that is created here (with its
    parents), before the computation that will fill it. With ``create=False`` (a dry run)
    nothing is created: the nearest existing ancestor must be a writable folder."""
    p = Path(path)
    if str(path) == "":
        raise ParameterError(f"{name} is empty: give a folder", parameter=name)
    if p.exists() and not p.is_dir():
        raise ParameterError(f"{name} = {str(path)!r} exists and is not a folder", parameter=name)
    if not create:
        anc = p.absolute()
        while not anc.exists():
            anc = anc.parent
        if not anc.is_dir() or not _writable_dir(anc):
            raise ParameterError(f"{name} = {str(path)!r} cannot be created: {str(anc)!r} is not a "
                                 "writable folder", parameter=name)
        return p
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"{name} = {str(path)!r} cannot be created ({exc.strerror})",
                             parameter=name) from None
    if not _writable_dir(p):
        raise ParameterError(f"{name} = {str(path)!r} is not a writable folder", parameter=name)
    return p
