"""The grown film's top-face fields of rows of dipoles and quadrupoles (:mod:`outer.growth_fields`):
the compliance formula against :mod:`outer.layer` for the bilayer compressed together, and the
impedance route against mode matching with the substrate's stretch taken to 1, each with a
tolerance and a reason.

Scaling: grown film thickness 1, film modulus 1, ``R = mu_substrate / mu_film``.
"""

import numpy as np
import pytest

from outer import growth_modes
from outer.errors import ParameterError
from outer.growth import regular_surface_strains
from outer.growth_fields import COMPONENTS, GrownFilm, fields_from_compliance, halfspace_compliance
from outer.layer import Source, interaction_matrices, moment_per_amplitude, source_field
from outer.stack import top_compliance
from outer.substrate import Substrate

EPS_C = 0.35252458177541046  # the package's eps_c (sulcasym.constants), kept out of outer/
KINDS = {"dipole": 1, "quadrupole": 2}
LS = [0.5, 2.0, 6.0]


def _scale(eps, L, kind, name) -> float:
    """The size of a row of unit sources' ``name`` at period ``L``: its half-space lattice
    term ``m (2/L) (2 pi/L)**p |c|`` (the regular parts of narrow quadrupole rows vanish like
    ``zeta(-2) = 0`` and are no scale of their own)."""
    r, j, _, _ = COMPONENTS[name]
    w = KINDS[kind]
    c = np.abs(halfspace_compliance(eps)[r, w - 1])
    return moment_per_amplitude(eps, kind) * (2 / L) * (2 * np.pi / L) ** (j + w - 1) * c


def _err(a, b, eps, L, kind, name) -> float:
    return abs(a - b) / max(abs(b), _scale(eps, L, kind, name))


@pytest.mark.parametrize("s", [Substrate(2.0), Substrate(10.0, 3.0), Substrate(0.3, 0.5)])
def test_formula_with_the_compressed_bilayers_compliance_is_outer_layer(s):
    # reason: the formula (signs, powers, lattice terms) is that of outer.layer's regular parts
    # and fields: with the compliance of the bilayer compressed together it must reproduce
    # outer.layer.interaction_matrices and source_field on the top face (two summations of the
    # same modes; the dipole's u1111 weights the high modes most: measured <= 2.1e-9 of its
    # scale, the rest <= 5e-10); tolerance 1e-8. The quadrupole's u1111 (p = 4) is left out:
    # the next order does not use it, and outer.layer's own sum of it is good to ~1e-7 only
    lam = 1 - EPS_C
    comp = lambda k: top_compliance(k, [lam, lam], s.slab)  # noqa: E731
    worst = 0.0
    for L in LS:
        for kind in KINDS:
            names = ("u11", "u2", "u1111") if kind == "dipole" else ("u11", "u2")
            a = fields_from_compliance(comp, EPS_C, L, kind, None, names)
            b = interaction_matrices([Source(0.0, "top", kind)], s.slab, EPS_C, L, names)
            for n in names:
                worst = max(worst, _err(a[n], b[n][0, 0], EPS_C, L, kind, n))
            for x in (0.3 * L, 0.5 * L):
                everywhere = tuple(n for n in COMPONENTS if kind == "dipole" or n != "u1111")
                off = fields_from_compliance(comp, EPS_C, L, kind, x, everywhere)
                f = source_field(np.array([[x], [0.0]]), Source(0.0, "top", kind), s.slab, EPS_C, L)
                for n in everywhere:
                    worst = max(worst, _err(off[n], f[n][0], EPS_C, L, kind, n))
    assert worst < 1e-8


@pytest.mark.parametrize("s", [Substrate(2.0), Substrate(10.0, 3.0), Substrate(0.3, 0.5),
                               Substrate(1.5), Substrate(30.0, 0.5)])
def test_impedance_route_matches_mode_matching(s):
    # reason: issue 27 item 1 for the fields the next order needs (u11, u2, u1111 of the dipole
    # row, u11 of the quadrupole row at the source; u2, u11 at L/2): the closed-form impedance
    # (outer.growth) against outer.stack with lam_s -> 1 (outer.growth_modes), the same formula
    # on two compliances; requirement 1e-7 of each component's scale (measured <= 1.3e-11 for
    # the components the next order uses, 2.2e-9 for the quadrupole's u1111, the high modes')
    a, b = GrownFilm(s), GrownFilm(s, compliance=growth_modes.compliance)
    worst = 0.0
    for L in LS:
        for kind in KINDS:
            src = [Source(0.0, "top", kind)]
            names = ("u11", "u2", "u1111")
            A = a.interaction_matrices(src, EPS_C, L, names)
            B = b.interaction_matrices(src, EPS_C, L, names)
            fa = a.surface_field(0.5 * L, src[0], EPS_C, L, ("u2", "u11"))
            fb = b.surface_field(0.5 * L, src[0], EPS_C, L, ("u2", "u11"))
            worst = max([worst] + [_err(A[n][0, 0], B[n][0, 0], EPS_C, L, kind, n) for n in names]
                        + [_err(fa[n], fb[n], EPS_C, L, kind, n) for n in fa])
    assert worst < 1e-7


def test_dipole_strain_is_the_growth_modules_and_matrices_are_consistent():
    # reason: u11 of the dipole row is outer.growth's regular surface strain (the same sum,
    # evaluated by another function: to 1e-12); off-diagonal entries of two sources are the
    # surface field at their offset, and reciprocal (Betti: equal rows of equal sources, 1e-12)
    s = Substrate(2.0, 3.0)
    film = GrownFilm(s)
    M = film.interaction_matrix([Source()], EPS_C, 2.0)
    assert M[0, 0] == pytest.approx(regular_surface_strains(s, EPS_C, [2.0])[0], rel=1e-12)
    two = [Source(0.0), Source(1.7)]
    M2 = film.interaction_matrices(two, EPS_C, 4.0, ("u11", "u2"))
    f = film.surface_field(1.7, Source(0.0), EPS_C, 4.0, ("u11", "u2"))
    assert M2["u11"][1, 0] == pytest.approx(f["u11"], rel=1e-12)
    assert M2["u2"][1, 0] == pytest.approx(f["u2"], rel=1e-12)
    assert M2["u11"][0, 1] == pytest.approx(M2["u11"][1, 0], rel=1e-12)


def test_halfspace_compliance_is_the_films_halfspace():
    # reason: the subtracted part is the compressed film's own half-space: at eps -> 0 the
    # unstressed half-space, C = 1 / (2 k) (outer.unstressed: K = 2 k 1), to O(eps) (1e-6 at
    # eps = 1e-6); reciprocity c12 = c21 at any strain (to round-off)
    assert np.allclose(halfspace_compliance(1e-6), 0.5 * np.eye(2), rtol=0, atol=1e-5)
    c = halfspace_compliance(EPS_C)
    assert c[0, 1] == pytest.approx(c[1, 0], rel=1e-12)


@pytest.mark.parametrize("call, parameter", [
    (lambda: GrownFilm("substrate"), "substrate"),
    (lambda: GrownFilm(Substrate(1.0), compliance=3), "compliance"),
    (lambda: GrownFilm(Substrate(1.0)).interaction_matrices([Source(0.0, "bottom")], EPS_C, 2.0), "sources"),
    (lambda: GrownFilm(Substrate(1.0)).interaction_matrices([Source(), Source(2.0)], EPS_C, 2.0), "sources"),
    (lambda: GrownFilm(Substrate(1.0)).interaction_matrices([Source()], EPS_C, 2.0, ("q",)), "components"),
    (lambda: GrownFilm(Substrate(1.0)).surface_field(2.0, Source(), EPS_C, 2.0), "x1"),
    (lambda: fields_from_compliance(lambda k: k, EPS_C, 2.0, "octupole", None), "kind"),
    (lambda: GrownFilm(Substrate(1.0)).interaction_matrix([Source()], 0.7, 2.0), "eps"),
])
def test_bad_input_is_refused_naming_the_parameter(call, parameter):
    # reason: failure is loud, one ParameterError naming the argument
    with pytest.raises(ParameterError) as e:
        call()
    assert e.value.parameter == parameter
