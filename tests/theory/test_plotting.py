"""Theory figures: no minimum marked at a pole, no backend switched at import."""

import subprocess
import sys

import numpy as np

from sulcasym.constants import InnerConstants
from sulcasym.plotting.theory import energy_minimum, plot_alpha, poles
from sulcasym.theory import alpha_curve, longest_stable_period

TEST = InnerConstants(eps_c=0.354, a=-1.0)  # literature eps_c, arbitrary a: test inputs


def test_pole_is_not_marked_as_the_energy_minimum():
    # reason: `plot alpha --support free --L-max 2.7` marked the pole L = 1.76 (alpha changes
    # sign through infinity, Delta E~ -> -inf) as the energy minimum
    L_top = 0.99 * longest_stable_period("free", TEST.eps_c)
    Ls = np.geomspace(0.3, L_top, 60)
    res = alpha_curve(Ls, "free", "one", TEST)
    a = np.array([r.alpha for r in res])
    E = np.array([r.reduced_energy for r in res])
    found = poles(Ls, a)
    assert len(found) == 1 and 1.6 < found[0] < 1.9  # the one pole of the free slab (README: 1.76)
    j = int(np.argmax(np.sign(a[1:]) != np.sign(a[:-1])))  # samples j, j + 1 flank the pole
    i, _ = energy_minimum(Ls, a, E)
    assert i is None or i not in (j, j + 1)  # whatever is marked is no neighbour of the pole
    assert int(np.argmin(E)) in (j, j + 1)  # the plain argmin would have marked the pole
    fig = plot_alpha(Ls, a, E)
    assert fig.axes  # the figure is built (and saved by the CLI test)


def test_importing_plotting_leaves_the_backend_alone():
    # reason: library code must not call matplotlib.use() at import (a notebook's inline
    # backend was switched to Agg)
    code = ("import matplotlib; matplotlib.use('svg'); import sulcasym.plotting.theory, sulcasym.plotting.simulation; "
            "print(matplotlib.get_backend())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "svg", out.stderr
