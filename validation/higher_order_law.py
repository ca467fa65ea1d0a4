"""Stored FE branches against the laws with no FE constant: an out-of-sample test of the h^4, h^5 terms.

For every stored branch of the given cases (default: the unsupported slab at ``L = 1.25`` and
1.75, one face and both, which no fit of ``validation/degree3_residuals.py`` used), the worst
``|eps_0 - law| / (h**2/|alpha|)`` for ``h <= 0.05`` with the branch's own offset (its tip's
``eps_c`` error, as in every item-1 table) for the laws

- the leading order and the two terms (depth relation resummed),
- plus the ``h**4`` term (:meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term`) at the inner
  solver's ``kappa_3`` (``--degree3``, clamped disc),
- plus the degree-4 ``h**5`` term (:meth:`~sulcasym.theory.next_order.NextOrderResult.quintic_term`)
  at the inner solver's ``lambda4`` with the derived log (``--degree4``), and at
  ``--lambda4-fe`` without it (the bonded-minus-sliding pairs' median in
  ``docs/data/next_order/degree3_residuals.md``, 3.63: an FE constant, from other cells).

Near ``1/alpha = 0`` (free ``L = 1.25`` with both faces has ``alpha = 4.9``, ``L = 1.75`` with
one face 47) ``h**2/|alpha|`` is small and the higher terms carry the branch; the table gives
the unit at ``h = 0.05`` beside the ratios.

    python validation/higher_order_law.py DIR [DIR ...] [--cases free:1.25:both ...] [--lambda4-fe 3.63]
                                            [--markdown FILE]

Takes a few seconds. The branches: ``sulcasym simulate --support free --L 1.25 --faces both
--json`` etc. (about 4 minutes each on one core, the default mesh).
"""

from __future__ import annotations

import argparse
import os

from branch_pairs import load_by_mesh
from higher_order_terms import DEGREE3_DATA, Theory, inner_kappa3, inner_lambda4, residuals
from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient
from provenance import markdown_output, repo_path
from sulcasym.constants import load_cached_constants

CASES = tuple(("free", L, f) for L in (1.25, 1.75) for f in ("one", "both"))


def parse_case(text: str) -> tuple:
    """``support:L:faces`` as a key."""
    try:
        support, L, faces = text.split(":")
        return support, round(float(L), 4), faces
    except ValueError:
        raise SystemExit(f"--cases {text!r}: give support:L:faces, e.g. free:1.25:both") from None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="+", help="directories with stored simulate --json records")
    p.add_argument("--cases", nargs="+", type=parse_case, default=list(CASES), help="support:L:faces")
    p.add_argument("--degree3", default=DEGREE3_DATA, help="JSON of validation/inner_degree3_response.py")
    p.add_argument("--degree4", default=os.path.join(os.path.dirname(DEGREE3_DATA), "degree4_response.json"),
                   help="JSON of validation/inner_degree4_response.py")
    p.add_argument("--lambda4-fe", type=float, default=3.63, help="lambda4 without the log, from the FE pairs")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the table to FILE, headed by the command that made it")
    args = p.parse_args(argv)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        report(args)


def report(args):
    """Print the table for the parsed command line ``args`` of :func:`main`."""
    c = load_cached_constants()
    k3, lam = inner_kappa3(args.degree3), inner_lambda4(args.degree4)
    if k3 is None or lam is None:
        raise SystemExit(f"--degree3 {args.degree3} / --degree4 {args.degree4}: missing or without the inner constants")
    c1, l4 = degree3_log_slope(c.a, c.eps_c), degree4_log_coefficient(c.b, c.eps_c)
    runs = load_by_mesh(args.dirs)
    rows = residuals(runs, Theory(c), 0.0, c1, (), (k3,), ((k3, lam, l4), (k3, args.lambda4_fe, 0.0)),
                        cases=tuple(args.cases))
    if not rows:
        raise SystemExit("no stored branch of the cases in the stores")
    print(f"kappa_3 = {k3:+.3f} (inner, {repo_path(args.degree3)}), lambda4 = {lam:.2f} with l4 = {l4:+.3f} "
          f"(inner, {repo_path(args.degree4)}), c1 = {c1:+.3f}; lambda4 = {args.lambda4_fe:.2f} without the log "
          f"(FE pairs of other cells)\n")
    print("Worst |eps_0 - law| / (h^2/|alpha|) for h <= 0.05, each branch's own offset; in brackets the worst "
          "|eps_0 - law| itself, in units of 1e-5\n")
    print("| case | mesh | h^2/abs(alpha) at h = 0.05 | leading | two terms resummed | + h^4 | + h^4 + h^5 (inner) | "
          "+ h^4 + h^5 (FE pairs' lambda4) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        k, a = r["key"], [1e5 * x for x in r["absolute"]]
        print(f"| {k[0]} L = {k[1]:g}, {k[2]} face{'s' if k[2] == 'both' else ''} | "
              f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {r['fan']} | {r['h2_over_alpha']:.2e} | "
              f"{r['leading']:.3f} | {r['resummed']:.3f} ({a[0]:.1f}) | {r['quartic'][0]:.3f} ({a[1]:.1f}) | "
              f"**{r['quintic'][0]:.3f}** ({a[2]:.1f}) | {r['quintic'][1]:.3f} ({a[3]:.1f}) |")


if __name__ == "__main__":
    main()
