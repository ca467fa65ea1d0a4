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
# # Fig. 2: an unsupported slab, `L = 2.4`
#
# Reproduces the paper's Fig. 2 from the package's own computations: the branches of sulci on
# one face and on both faces (nonlinear FE and leading-order theory, both subcritical), the
# branch of smoothly buckled deformations that bifurcates at the flexural threshold of the
# linear theory, deformed cells at labelled points, and (inset) the energy `Delta E(eps)` per
# period of each branch.
#
# Lengths are in slab thicknesses; `eps_c` and `a` come from the package cache. Runtime: the
# full-resolution notebook was not timed as a whole (one branch takes about 7-15 minutes on
# 2 cores, so about half an hour); `QUICK = True` (set by the test that executes this
# notebook) uses coarse meshes and short branches, about 2-5 minutes.

# %%
import pathlib

import matplotlib.pyplot as plt
import numpy as np

from outer import eps_biot
from sulcasym import BuckledSpec, SimulationSpec, buckled_branch, compare, load_cached_constants, simulate
from sulcasym.plotting.simulation import draw_deformed

QUICK = globals().get("QUICK", False)
OUT = pathlib.Path(globals().get("OUT", "fig2_output"))
OUT.mkdir(parents=True, exist_ok=True)
constants = load_cached_constants()
L = 2.4
options = dict(quick=True, r_min=1e-3, h_max=0.07) if QUICK else dict(quick=False)
buckled_spec = BuckledSpec(L=L, n_points=10, max_halvings=2) if QUICK else BuckledSpec(L=L)

# %% [markdown]
# ## The three branches

# %%
results, records = {}, {}
for faces in ("one", "both"):
    res = simulate(SimulationSpec("free", L, faces=faces, **options))
    results[faces], records[faces] = res, compare(res, constants)
    r = records[faces]
    print(f"{faces:>4} face(s): alpha_fe = {r['alpha_fe']:+.3f}, theory {r['alpha_theory']:+.3f}; "
          f"eps_c_fe = {r['eps_c_fe']:.5f} ({res.seconds:.0f} s)")
buckled = buckled_branch(buckled_spec)
print(f"buckled: from eps_b = {buckled.eps_buckling:.5f}, {len(buckled.points)} points, "
      f"ends: {buckled.stopped} ({buckled.seconds:.0f} s)")

# %% [markdown]
# ## Bifurcation diagram, deformations and energies

# %%
fig = plt.figure(figsize=(11, 7))
colours = {"one": ("darkred", "lightcoral"), "both": ("navy", "lightskyblue")}
ax = fig.add_subplot(2, 1, 2)
labelled = []
for faces in ("one", "both"):
    p, r = results[faces].points, records[faces]
    dark, light = colours[faces]
    ax.plot([q.eps for q in p], [q.h for q in p], "-", color=dark, label=f"sulci, {faces} face(s): simulation")
    hh = np.linspace(0, max(q.h for q in p), 200)
    ax.plot(r["eps_c"] + hh**2 / r["alpha_theory"], hh, "-", color=light, label=f"sulci, {faces} face(s): theory")
    deepest = max(results[faces].states)
    labelled.append((faces, results[faces].cell, results[faces].states[deepest]))
bp = buckled.points
ax.plot([q.eps for q in bp], [q.h for q in bp], "k-", label="buckled")
labelled.append(("buckled", buckled.cell, buckled.states[-1]))
ax.plot([constants.eps_c], [0], "rD", label=r"$\epsilon_c$ (inner)")
ax.plot([buckled.eps_buckling], [0], "rx", ms=9, label=r"flexural threshold")
ax.axvline(eps_biot(), color="grey", ls=":", lw=1, label="Biot")
for k, (_, cell, st) in enumerate(labelled):
    ax.annotate(str(k + 1), (st.eps, cell.h(st)), textcoords="offset points", xytext=(4, 4))
ax.set_xlabel(r"$\epsilon$")
ax.set_ylabel("$h$")
ax.legend(fontsize=7, ncol=2)
inset = ax.inset_axes([0.03, 0.45, 0.28, 0.5])
for faces in ("one", "both"):
    p = results[faces].points
    inset.plot([q.eps for q in p], [2 * q.energy_excess for q in p], color=colours[faces][0])
inset.plot([q.eps for q in bp], [2 * q.energy_excess for q in bp], "k-")
inset.set_title(r"$\Delta E$ per period", fontsize=7)
inset.tick_params(labelsize=6)
for k, (name, cell, st) in enumerate(labelled):
    a = fig.add_subplot(2, len(labelled), k + 1)
    draw_deformed(a, cell, st)
    a.set_title(f"{k + 1}: {name}, eps = {st.eps:.4f}", fontsize=9)
    a.set_xticks([])
    a.set_yticks([])
fig.tight_layout()
fig.savefig(OUT / "fig2.png", dpi=130)
summary = {faces: (records[faces]["alpha_fe"], records[faces]["alpha_theory"]) for faces in records}
print(summary)
