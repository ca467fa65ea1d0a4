"""The paper's Fig. 1c from a sweep table: ``alpha(L)`` of the theory against the FE points.

Scaling: lengths by the reference slab thickness. No physics here: the theory curve is
:func:`sulcasym.theory.alpha` with the given inner constants, the points are the table's
``alpha_fe`` (slope of ``h**2(eps)``) and ``alpha_fe_energy`` (energy route), the error bars
their window spreads (the range of fits a reader might equally choose,
:func:`sulcasym.fe.comparison.window_spread`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["draw_alpha_sweep", "plot_alpha_sweep"]


def _bars(values, lo, hi):
    """Asymmetric error bars ``[value - lo, hi - value]`` (clipped at 0: the spread need not
    contain the default fit)."""
    v, lo, hi = (np.asarray(x, dtype=float) for x in (values, lo, hi))
    return np.vstack([np.clip(v - lo, 0, None), np.clip(hi - v, 0, None)])


def draw_alpha_sweep(ax, table, constants, support: str, faces: str = "one", n_curve: int = 40,
                     substrate=None):
    """Draw the theory ``alpha(L)`` and the table's successful FE rows of ``support``/``faces``
    (``support='substrate'``: of the :class:`~outer.substrate.Substrate` ``substrate``) on
    ``ax``; returns the rows drawn."""
    from ..theory import alpha

    rows = table[(table["support"] == support) & (table["faces"] == faces) & (table["status"] == "ok")]
    if support == "substrate":
        rows = rows[(rows["substrate_modulus"] == substrate.modulus) & (rows["substrate_depth"] == substrate.depth)]
    rows = rows.sort_values("L")
    L_lo, L_hi = (rows["L"].min(), rows["L"].max()) if len(rows) else (0.5, 8.0)
    Lt = np.linspace(min(L_lo, 0.5), max(L_hi, 8.0), n_curve)
    curve = []
    for L in Lt:
        try:
            curve.append(alpha(float(L), substrate or support, faces, constants).alpha)
        except ValueError:  # ParameterError: e.g. a free slab already buckled at eps_c
            curve.append(np.nan)
    what = substrate.describe() if substrate is not None else f"{support} slab"
    ax.plot(Lt, curve, color="tab:blue", label="theory")
    for col, fmt, label in (("alpha_fe", "ko", r"FE: slope of $h^2(\epsilon)$"),
                            ("alpha_fe_energy", "rs", "FE: energy route")):
        ax.errorbar(rows["L"], rows[col], _bars(rows[col], rows[f"{col}_spread_lo"], rows[f"{col}_spread_hi"]),
                    fmt=fmt, ms=4, mfc="none" if fmt == "rs" else None, capsize=2, lw=0.8, label=label)
    ax.set_xlabel("$L$")
    ax.set_ylabel(r"$\alpha$")
    ax.set_title(f"{what}, sulci on {faces} face{'s' if faces == 'both' else ''}", fontsize=9)
    ax.legend(fontsize=8)
    return rows


def plot_alpha_sweep(table, path, constants, dpi: int = 110, n_curve: int = 40) -> None:
    """Fig. 1c for every problem of ``table`` (support, faces and a film's substrate): one
    panel each, written to ``path`` (the theory at ``n_curve`` periods, ~0.2 s each)."""
    from matplotlib.figure import Figure

    from outer.substrate import Substrate

    R = table["substrate_modulus"] if "substrate_modulus" in table else [None] * len(table)
    D = table["substrate_depth"] if "substrate_depth" in table else [None] * len(table)
    groups = list(dict.fromkeys(
        (s, f, Substrate(r, d) if s == "substrate" else None)
        for s, f, r, d in zip(table["support"], table["faces"], R, D)))
    fig = Figure(figsize=(4.6 * len(groups), 3.8))
    axes = fig.subplots(1, len(groups), squeeze=False)
    for ax, (support, faces, substrate) in zip(axes[0], groups):
        draw_alpha_sweep(ax, table, constants, support, faces, n_curve, substrate)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
