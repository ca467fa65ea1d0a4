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
# # A cortex that grows on white matter: creases or wrinkles, at what growth ratio and spacing
#
# A film (the cortex, a swelling gel layer) grows in-plane by a ratio `g` on a substrate (white
# matter, a dry gel) that does not grow and carries no stress until the film pushes on it
# (`loading = "growth"`, {mod}`outer.growth`). Before any instability the film is in homogeneous
# compression at its strain `eps = 1 - 1/g`. Lengths are in units of the grown cortical
# thickness; `R = mu_white / mu_grey` is the modulus ratio. The crease sets in at
# `g_c = 1/(1 - eps_c)` whatever `R`; wrinkles at the minimum over the period of `g_w(L; R)`.
# Below `R*` the grown cortex wrinkles first; above it, it creases, and the matching theory
# gives the spacing `L*` selected at onset and whether the creases deepen gradually
# (supercritical, `alpha > 0`) or jump (subcritical).
#
# The theory's outer problem is checked by two routes that agree to 1e-10
# (`tests/outer/test_growth.py`); the last section compares it with the nonlinear finite
# elements of a grown film (`sulcasym simulate --loading growth`, records in
# `docs/data/growth_fe/`). Runtime: about 15 s (`QUICK = True`: 12 modulus ratios instead of 30).

# %%
import pathlib

import matplotlib.pyplot as plt
import numpy as np

from sulcasym import load_cached_constants, phase_diagram

QUICK = globals().get("QUICK", False)
OUT = pathlib.Path(globals().get("OUT", "growing_cortex_output"))
OUT.mkdir(parents=True, exist_ok=True)
constants = load_cached_constants()
ratios = np.geomspace(0.1, 20.0, 12 if QUICK else 30)
g_c = 1.0 / (1.0 - constants.eps_c)
print(f"eps_c = {constants.eps_c:.6f}, g_c = {g_c:.6f}, a = {constants.a:.6f}")

# %% [markdown]
# ## The phase diagram in growth ratio
#
# For each `R`: the growth ratio at which the flat cortex first becomes unstable (the lower of
# `g_c` and the minimal `g_w`), on a half-space of white matter and on a layer of depth 3 on a
# rigid base (a skull, a dish).

# %%
diagrams = {"half-space": phase_diagram(ratios, None, constants, "growth"),
            "D = 3": phase_diagram(ratios, 3.0, constants, "growth")}
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
for (name, d), style in zip(diagrams.items(), ("-", "--")):
    R = np.array([r.R for r in d.rows])
    g_w = 1.0 / (1.0 - np.array([r.eps_wrinkle for r in d.rows]))
    ax1.plot(R, g_w, style, color="tab:orange", label=f"wrinkling, min over L ({name})")
    crease = np.array([r.first_instability == "crease" for r in d.rows])
    L_star = np.array([r.L_star for r in d.rows])
    super_ = np.array([r.nature == "supercritical" for r in d.rows])
    ax2.plot(R[crease & super_], L_star[crease & super_], "o" if style == "-" else "s",
             mfc="tab:blue" if style == "-" else "none", color="tab:blue",
             label=f"crease spacing L*, supercritical ({name})")
    pole = np.array([r.selection == "pole" for r in d.rows])
    ax2.plot(R[pole], L_star[pole], "D", mfc="none", color="0.4" if style == "-" else "0.7",
             label=f"pole of alpha: nature at the next order ({name})")
    print(f"{name}: R* = {d.R_star:.4f}; "
          + ", ".join(f"R = {r.R:.3g}: L* = {r.L_star:.3f} ({r.nature})"
                      for r in d.rows if r.first_instability == "crease"))
ax1.axhline(g_c, color="tab:blue", label=f"creasing, g_c = {g_c:.4f}")
ax1.axvline(diagrams["half-space"].R_star, color="0.4", ls=":", lw=0.8)
ax1.set_ylabel("growth ratio g at the first instability")
ax1.set_ylim(1.0, 2.0)
ax1.legend(frameon=False, fontsize=7)
ax2.set_xscale("log")
ax2.set_xlabel(r"modulus ratio $R = \mu_{white} / \mu_{grey}$")
ax2.set_ylabel("spacing L* / cortical thickness (grown)")
ax2.legend(frameon=False, fontsize=7)
fig.savefig(OUT / "growing_cortex.png", dpi=150, bbox_inches="tight")

# %% [markdown]
# Where the white matter is stiffer than about `R* = 0.87` of the grey, the grown cortex creases
# first, at `g_c = 1.544` whatever `R`, with a spacing of about two cortical thicknesses that
# shrinks toward the bonded slab's as the substrate stiffens; softer white matter lets the cortex
# wrinkle first, at a growth ratio that falls with `R`. Near `R = 1` the grown cortex wrinkles
# much earlier than a film compressed together with its substrate (`R* = 0.65` there): the
# unstressed substrate resists less.

# %% [markdown]
# ## The finite-element check
#
# `python validation/growth_fe.py --out docs/data/growth_fe` runs `sulcasym simulate --support
# substrate --loading growth` on a substrate of depth 3 (full resolution): the grown film is
# meshed in its own frame, the unstressed substrate's reference moving with the growth
# ({class}`inner.core.neohooke.MovingReference`). On the crease side (`R = 2`, 10 at `L = 2`)
# the branch's `alpha_fe` (energy route) against the theory's `alpha` of the grown film; on
# the wrinkle side (`R = 0.5`) the strain at which the flat film's discrete tangent first has an
# unstable mode against the wrinkling theory for the cell's periods.

# %%
import json

from sulcasym import alpha as pattern_alpha
from outer.substrate import Substrate

FE_DATA = pathlib.Path(globals().get("FE_DATA", pathlib.Path(pattern_alpha.__code__.co_filename).resolve()
                                     .parents[2] / "docs" / "data" / "growth_fe"))
records = [json.loads(p.read_text()) for p in sorted(FE_DATA.glob("*.json"))] if FE_DATA.is_dir() else []
checks = []
for r in records:
    R, L = r["substrate_modulus"], r["L"]
    if r["first_instability"] == "crease":
        theory = pattern_alpha(L, Substrate(R, r["substrate_depth"]), constants=constants, loading="growth").alpha
        err = r["alpha_fe_energy"] / theory - 1
        checks.append(("crease", R, L, err))
        print(f"R = {R:g}, L = {L:g}: creases first; alpha_fe = {r['alpha_fe_energy']:.4f} (energy route), "
              f"theory {theory:.4f} ({100 * err:+.2f}%); g_c,fe = {r['growth_ratio_c_fe_energy']:.5f}, "
              f"g_c = {g_c:.5f}")
    else:
        e, ew = r["flat_instability_fe"], r["wrinkling_theory"]
        err = (1 - ew) / (1 - e) - 1  # in the growth ratio
        checks.append(("wrinkle", R, L, err))
        print(f"R = {R:g}, L = {L:g}: wrinkles first; FE g = {1 / (1 - e):.5f}, theory g_w = {1 / (1 - ew):.5f} "
              f"({err:+.1e}), below g_c = {g_c:.5f}")
