"""The validation layer (outer.validate) and the validated API, by property-based tests.

The properties: whatever a caller passes, the public functions return a finite answer or raise
:class:`ParameterError` (never another exception, never a silent wrong number); the bounds
are where they say; and the linear threshold search brackets the flexural (Euler) root for
every accepted period. The constants are explicit test inputs (eps_c = 0.354 literature, a =
-1.0 arbitrary: alpha scales like 1/a).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from outer.errors import ParameterError
from outer.modes import SUPPORTS, Slab
from outer.thresholds import buckling_strain, check_flat_stable
from outer.validate import (A_MAX, A_MIN, L_MAX, L_MIN, check_int, check_output_dir,
                            check_output_file, check_period, check_real)
from sulcasym.constants import InnerConstants
from outer.pattern import FACES
from sulcasym.theory import alpha, alpha_curve, longest_stable_period, select_wavelength

TEST = InnerConstants(eps_c=0.354, a=-1.0)
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])

anything = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                     st.booleans(), st.text(max_size=4), st.none(), st.just([1.0]))
in_range = st.floats(math.log10(L_MIN), math.log10(L_MAX)).map(lambda x: 10.0**x)


@SETTINGS
@given(L=st.one_of(anything, in_range), support=st.sampled_from(SUPPORTS),
       faces=st.sampled_from(FACES))
def test_alpha_is_finite_or_a_parameter_error(L, support, faces):
    # reason: the issue's property: no input gives another exception or a non-finite number
    try:
        r = alpha(L, support, faces, TEST)
    except ParameterError as exc:
        assert str(exc)  # a sentence, not an empty error
        return
    assert math.isfinite(r.alpha) and math.isfinite(r.reduced_energy)
    assert L_MIN <= r.pattern.L <= L_MAX  # only periods in the documented range get answers
    assert r.nature == ("supercritical" if r.alpha > 0 else "subcritical")


@SETTINGS
@given(value=anything)
def test_check_real_accepts_only_finite_reals(value):
    # reason: bools and strings are numbers to float(); the layer must refuse them by type
    try:
        x = check_real(value, "x")
    except ParameterError as exc:
        assert exc.parameter == "x"
        assert isinstance(value, (bool, str, type(None), list)) or not math.isfinite(float(value))
        return
    assert not isinstance(value, (bool, str)) and math.isfinite(x) and x == float(value)


@SETTINGS
@given(L=st.floats(allow_nan=True, allow_infinity=True))
def test_period_bounds_are_the_stated_ones(L):
    # reason: the documented range is exactly L_MIN <= L <= L_MAX, stated in the message
    if math.isfinite(L) and L_MIN <= L <= L_MAX:
        assert check_period(L) == L
    else:
        with pytest.raises(ParameterError, match="L"):
            check_period(L)


@SETTINGS
@given(a=st.floats(allow_nan=True, allow_infinity=True))
def test_dipole_must_be_negative_and_of_order_one(a):
    # reason: a >= 0 flips the sign of alpha (every pattern "subcritical"); tiny |a| gives
    # alpha ~ 1/a of any size: both were accepted silently before
    if math.isfinite(a) and A_MIN <= a <= A_MAX:
        assert InnerConstants(0.35, a).a == a
    else:
        with pytest.raises(ParameterError, match="must be negative|real number|not a number"):
            InnerConstants(0.35, a)


@pytest.mark.parametrize("bad", [True, 1.5, "3", None, np.float64(3.0)])
def test_counts_are_integers(bad):
    # reason: a count given as a float or a bool is a caller's mistake, not a rounding
    with pytest.raises(ParameterError, match="n must be an integer"):
        check_int(bad, "n", lo=1)


@settings(max_examples=4, deadline=None)
@given(L=st.floats(math.log10(30.0), math.log10(L_MAX)).map(lambda x: 10.0**x))
def test_threshold_search_brackets_the_euler_strain(L):
    # reason: for a free slab the longest harmonic buckles at the Euler strain
    # pi**2 / (3 L**2) (1 + O(1/L**2)); the old grid started at 1e-6 and missed it for L > 1.8e3
    # (or returned a higher harmonic); the plate correction is below 1% for L >= 30
    t = buckling_strain(Slab("free"), L)
    euler = np.pi**2 / (3 * L**2)
    assert t is not None and abs(t.eps / euler - 1) < 1e-2
    assert t.k == pytest.approx(2 * np.pi / L, rel=1e-12)  # the first harmonic, not a higher one


def test_supported_slabs_have_no_spurious_threshold_at_the_longest_period():
    # reason: at L = 1e12 the old search reported a buckling at its first grid strain 1e-6;
    # L_MAX is now refused, and at L_MAX itself there is nothing below Biot's
    for support in ("sliding", "bonded"):
        assert buckling_strain(Slab(support), L_MAX) is None
        with pytest.raises(ParameterError, match="L <= 1000"):
            buckling_strain(Slab(support), 1e12)


def test_free_slab_refusal_states_the_longest_stable_period():
    # reason: the refusal must give the limit a user can act on (L < 2.73 at eps_c = 0.354)
    L_max = longest_stable_period("free", 0.354)
    with pytest.raises(ParameterError, match=f"L < {L_max:.5g}"):
        check_flat_stable(Slab("free"), 0.354, 3.0)
    check_flat_stable(Slab("free"), 0.354, 0.99 * L_max)  # just below: accepted


@pytest.mark.parametrize("call", [
    lambda: alpha(True, "sliding", "one", TEST),
    lambda: alpha_curve("23", "sliding", "one", TEST),
    lambda: alpha_curve([], "sliding", "one", TEST),
    lambda: select_wavelength("sliding", "one", TEST, n_grid=1),
    lambda: select_wavelength("sliding", "one", TEST, L_range=(5.0, 1.0)),
    lambda: longest_stable_period("free", 0.9),
    lambda: check_flat_stable(Slab("free"), -1.0, 2.0),
    lambda: buckling_strain(Slab("free"), 2.4, n_max=0),
    lambda: alpha(2.0, "sliding", "one", {"eps_c": 0.35, "a": -1.0}),
])
def test_the_issues_api_calls_are_refused(call):
    # reason: each of these returned an answer before (issue 15's list)
    with pytest.raises(ParameterError):
        call()


def test_output_paths(tmp_path):
    # reason: output paths are checked before any computation, with the parameter named
    assert check_output_file(tmp_path / "x.png", suffixes={"png"}) == tmp_path / "x.png"
    for bad, match in [(tmp_path / "x.txt", "file type"), (tmp_path / "no" / "x.png", "does not exist"),
                       (tmp_path, "is a folder")]:
        with pytest.raises(ParameterError, match=match):
            check_output_file(bad, suffixes={"png"})
    (tmp_path / "f").write_text("")
    with pytest.raises(ParameterError, match="not a folder"):
        check_output_dir(tmp_path / "f")
    assert check_output_dir(tmp_path / "new" / "deeper") == tmp_path / "new" / "deeper"
