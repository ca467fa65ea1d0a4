"""Pairs of stored FE branches on one tip mesh, and their difference at the depths both visited.

Scaling: lengths by the slab thickness (``h`` the crease depth), strains nominal.

Two energy-route branches on the same tip mesh, traced through the same depths, differ at each
depth by what their patterns do differently; the FE's ``eps_c`` error at the top tip cancels
to the extent that it is the same in both cells
(:func:`sulcasym.fe.fits.shared_depth_difference`). Branches are keyed by their tip mesh
(:func:`load_by_mesh`) and pair up when they have the same period, mesh resolution and top-tip
mesh (:func:`pairs`; the bottom corner's refinement differs between a one-face and a both-faces
cell by design).
"""

from __future__ import annotations

import numpy as np

from fe_branches import arrays, mesh_signature, record_fan, record_mesh, stored_records
from sulcasym.fe.fits import shared_depth_difference


def load_by_mesh(dirs) -> dict:
    """``{(support, L, faces, quick, mesh signature, fan): record}`` of every stored branch
    (the newest file wins)."""
    return {(rec["support"], round(float(rec["L"]), 4), rec["faces"], bool(rec["quick"]),
             mesh_signature(record_mesh(rec)), record_fan(rec)): rec for rec in stored_records(dirs)}


def pairs(runs: dict) -> list:
    """``(label, key_a, key_b)``: both faces against one face (unsupported slab), free against
    sliding with one face (at ``L <= 1`` the control) and bonded against sliding, on the same
    mesh."""
    out = []
    for k in sorted(runs):
        s, L, faces, *rest = k
        if s == "free" and faces == "both" and ("free", L, "one", *rest) in runs:
            out.append(("both - one", k, ("free", L, "one", *rest)))
        if s == "free" and faces == "one" and ("sliding", L, "one", *rest) in runs:
            # at L <= 1 a control (the support hardly matters); wider, a test of the same-face
            # quadrupole term with the free slab's large Mq
            out.append(("free - sliding (control)" if L <= 1.0 else "free - sliding, one face", k,
                        ("sliding", L, "one", *rest)))
        if s == "bonded" and faces == "one" and ("sliding", L, "one", *rest) in runs:
            out.append(("bonded - sliding", k, ("sliding", L, "one", *rest)))
    return out


def pair_difference(runs: dict, ka, kb) -> tuple[np.ndarray, np.ndarray]:
    """``(h, eps_0,a - eps_0,b)`` at the depths both branches of the pair visited."""
    ha, _, ya, _ = arrays(runs[ka])
    hb, _, yb, _ = arrays(runs[kb])
    return shared_depth_difference(ha, ya, hb, yb)
