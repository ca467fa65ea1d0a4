# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     name: python3
# ---

# %% [markdown]
# # Fig. 1: sulci in a freely sliding supported slab
#
# Reproduces the paper's Fig. 1 from the package's own computations (nothing is read from
# the paper):
#
# * **(a)** deformed periodic cells at three points of the `L = 2` branch, coloured by
#   `W(F_s) - W(F_r)`, and the bifurcation diagram `h(eps)` (nonlinear FE and the leading-order
#   theory `h^2 = alpha (eps - eps_c)`); inset: the reduced energy `Delta E~(L)` (theory curve,
#   FE points).
# * **(b)** bifurcation diagrams for several periods `L`, with linear near-threshold fits.
# * **(c)** `alpha(L)`: theory curve and FE points, two ways: the slope of the branch
#   `h^2(eps)` and the energy route (the strains where each crease costs no energy; see
#   `inner.slab.branch`), which is free of the contact front's strain steps.
#
# Lengths are in slab thicknesses. The inner constants (`eps_c`, `a`) come from the package
# cache (`sulcasym inner`). Runtime: full resolution about 5-15 minutes per period on 2 cores;
# `QUICK = True` (set by the test that executes this notebook) uses coarse meshes and two
# periods, about 2-3 minutes in all.
#
# Jupytext percent format: open as a notebook with `jupytext --to notebook`, or run as a script.

# %%
import pathlib

import matplotlib.pyplot as plt
import numpy as np

from sulcasym import SimulationSpec, alpha, compare, load_cached_constants, reduced_energy, simulate
from sulcasym.plotting.simulation import draw_deformed

QUICK = globals().get("QUICK", False)
OUT = pathlib.Path(globals().get("OUT", "fig1_output"))
OUT.mkdir(parents=True, exist_ok=True)
constants = load_cached_constants()

if QUICK:  # coarse tip (r_min 1e-3), short branches
    periods = [2.0, 3.0]
    options = dict(quick=True, r_min=1e-3, h_max=0.07)
else:  # the paper's periods
    periods = [0.5, 2.0, 3.0, 4.29, 8.0]
    options = dict(quick=False)

# %% [markdown]
# ## The simulations (one branch per period)

# %%
results, records = {}, {}
for L in periods:
    res = simulate(SimulationSpec("sliding", L, **options))
    results[L], records[L] = res, compare(res, constants)
    r = records[L]
    print(f"L = {L:5.2f}: alpha_fe = {r['alpha_fe']:.3f} (energy route {r['alpha_fe_energy']:.3f})  "
          f"alpha_theory = {r['alpha_theory']:.3f}  ({100 * r['alpha_rel_error']:+.1f} %, "
          f"{100 * r['alpha_energy_rel_error']:+.1f} %), eps_c_fe = {r['eps_c_fe']:.5f}  ({res.seconds:.0f} s)")

# %% [markdown]
# ## (a) Deformations and the bifurcation diagram at `L = 2`

# %%
res2, rec2 = results[2.0], records[2.0]
fig = plt.figure(figsize=(11, 6))
states = sorted(res2.states.items())
for k, (h, st) in enumerate(states):
    ax = fig.add_subplot(2, len(states), k + 1)
    draw_deformed(ax, res2.cell, st)
    ax.set_title(f"{k + 1}: h = {h:.3f}, eps = {st.eps:.4f}", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
ax = fig.add_subplot(2, 2, 3)
h = np.array([p.h for p in res2.points])
eps = np.array([p.eps for p in res2.points])
ax.plot(eps, h, "-", color="navy", label="simulation")
hh = np.linspace(0, h.max(), 200)
ax.plot(rec2["eps_c"] + hh**2 / rec2["alpha_theory"], hh, "-", color="lightskyblue", label="theory")
ax.axhline(0, color="green", lw=1, label="reference $x_r$")
for k, (hk, st) in enumerate(states):
    ax.annotate(str(k + 1), (st.eps, hk), textcoords="offset points", xytext=(4, -10))
ax.set_xlabel(r"$\epsilon$")
ax.set_ylabel("$h$")
ax.legend(fontsize=8)
ax = fig.add_subplot(2, 2, 4)
Lt = np.linspace(0.5, 8, 60)
ax.plot(Lt, [reduced_energy(L, "sliding", constants=constants) for L in Lt], color="tab:blue", label="theory")
ax.plot(periods, [records[L]["reduced_energy_fe"] for L in periods], "ko", label="simulation")
ax.set_xlabel("$L$")
ax.set_ylabel(r"$\Delta\tilde E$")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(OUT / "fig1a.png", dpi=130)

# %% [markdown]
# ## (b) Bifurcation diagrams for several periods

# %%
fig, ax = plt.subplots(figsize=(5, 4))
for L in periods:
    p = results[L].points
    line, = ax.plot([q.eps for q in p], [q.h for q in p], "-", label=f"L = {L:g}")
    r = records[L]
    hl = np.linspace(0, max(q.h for q in p), 50)
    ax.plot(r["eps_c_fe_linear_fit"] + hl**2 / r["alpha_fe_linear_fit"], hl, "--", color=line.get_color(), lw=0.8)
ax.set_xlabel(r"$\epsilon$")
ax.set_ylabel("$h$")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(OUT / "fig1b.png", dpi=130)

# %% [markdown]
# ## (c) `alpha(L)`: simulation and theory

# %%
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(Lt, [alpha(L, "sliding", constants=constants).alpha for L in Lt], color="tab:blue", label="theory")
ax.errorbar(periods, [records[L]["alpha_fe"] for L in periods], [records[L]["alpha_fe_stderr"] for L in periods],
            fmt="ko", label="simulation: slope of $h^2(\\epsilon)$")
ax.errorbar(periods, [records[L]["alpha_fe_energy"] for L in periods],
            [records[L]["alpha_fe_energy_stderr"] for L in periods], fmt="rs", mfc="none",
            label="simulation: energy route")
ax.set_xlabel("$L$")
ax.set_ylabel(r"$\alpha$")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(OUT / "fig1c.png", dpi=130)
summary = {L: (records[L]["alpha_fe"], records[L]["alpha_fe_energy"], records[L]["alpha_theory"]) for L in periods}
print(summary)

# %% [markdown]
# ## (c) from a sweep table: `alpha(L)` at many periods
#
# `sulcasym sweep` (docs/sweep.md) runs the simulations of many periods on a Dask cluster and
# writes one table; the committed full-resolution table is `docs/data/fig1c_sweep.csv`
# (`SWEEP_TABLE` names another). Drawn in full mode, or in quick mode when `SWEEP_TABLE` is given.

# %%
import pandas as pd

from sulcasym.plotting.sweep import draw_alpha_sweep

SWEEP_TABLE = globals().get("SWEEP_TABLE")
if SWEEP_TABLE is None and not QUICK:
    SWEEP_TABLE = pathlib.Path(theory.__file__).resolve().parents[1] / "docs" / "data" / "fig1c_sweep.csv"
if SWEEP_TABLE is not None and pathlib.Path(SWEEP_TABLE).is_file():
    table = pd.read_csv(SWEEP_TABLE, comment="#")
    fig, ax = plt.subplots(figsize=(5, 4))
    draw_alpha_sweep(ax, table, constants, "sliding")
    fig.tight_layout()
    fig.savefig(OUT / "fig1c_sweep.png", dpi=130)
