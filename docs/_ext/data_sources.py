"""The builders of the ``{data-table}`` directive: one function per table, each reading its files.

A builder takes the directive's options and returns ``Table(header, rows, files, caption)``;
``files`` are the data files it read (the page is rebuilt when one changes). Numbers are
formatted here, never typed: a table always shows what its file holds. The few builders whose
source is the package itself (the theory's own numbers) say so in their docstring.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
DATA = DOCS / "data"
INNER_CONSTANTS = ROOT / "inner" / "data" / "inner_constants.json"
TIP_THRESHOLDS = ROOT / "inner" / "data" / "slab_tip_thresholds.json"


@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]
    files: list[Path] = field(default_factory=list)
    caption: str | None = None


BUILDERS = {}


def builder(name):
    def register(f):
        BUILDERS[name] = f
        return f
    return register


def _csv(path: Path) -> list[dict]:
    with path.open() as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def _pct(x) -> str:
    v = _num(x)
    return "" if math.isnan(v) else f"{100 * v:+.1f}%"


def _f(x, fmt=".4f", missing="—") -> str:
    v = _num(x)
    return missing if v is None or math.isnan(v) else format(v, fmt)


def _mesh(row) -> str:
    return "quick" if str(row.get("quick")) in ("True", "true", "1") else "full"


# --- the slab FE against the theory (sweeps) ------------------------------------------------

@builder("fig1c-sweep")
def fig1c_sweep(opts) -> Table:
    """Every task of the full-resolution Fig. 1c sweep (``docs/data/fig1c_sweep.csv``)."""
    path = DATA / "fig1c_sweep.csv"
    rows = [r for r in _csv(path) if not opts.get("support") or r["support"] == opts["support"]]
    rows.sort(key=lambda r: (r["support"] != "sliding", _num(r["L"])))
    header = ["support", "`L`", "dofs", "`alpha` theory", "`alpha_fe`, energy route", "`alpha_fe`, direct fit",
              "`eps_c_fe` (energy route)", "FE dipole `a`", "`Delta E~` FE / theory"]
    out = []
    for r in rows:
        out.append([r["support"], f"{_num(r['L']):g}", f"{int(_num(r['n_dofs'])):,}", _f(r["alpha_theory"]),
                    f"{_f(r['alpha_fe_energy'])} ({_pct(r['alpha_energy_rel_error'])})",
                    f"{_f(r['alpha_fe'])} ({_pct(r['alpha_rel_error'])})", _f(r["eps_c_fe_energy"], ".6f"),
                    _f(r["a_fe_energy"]), f"{_f(r['reduced_energy_fe'], '.3f')} / {_f(r['reduced_energy_theory'], '.3f')}"])
    return Table(header, out, [path])


@builder("next-order-sweep")
def next_order_sweep(opts) -> Table:
    """The unsupported slab and the quick meshes (``docs/data/next_order_sweep.csv``)."""
    path = DATA / "next_order_sweep.csv"
    rows = [r for r in _csv(path) if not opts.get("support") or r["support"] == opts["support"]]
    header = ["support", "faces", "`L`", "mesh", "`alpha` theory", "`alpha_fe`, energy route", "`alpha_fe`, direct fit",
              "`Delta E~` FE / theory"]
    out = []
    for r in rows:
        if r["status"] != "ok":
            out.append([r["support"], r["faces"], f"{_num(r['L']):g}", _mesh(r), "", f"failed: {r['error']}", "", ""])
            continue
        out.append([r["support"], r["faces"], f"{_num(r['L']):g}", f"{_mesh(r)} ({int(_num(r['n_dofs'])):,} dofs)",
                    _f(r["alpha_theory"]), f"{_f(r['alpha_fe_energy'])} ({_pct(r['alpha_energy_rel_error'])})",
                    f"{_f(r['alpha_fe'])} ({_pct(r['alpha_rel_error'])})",
                    f"{_f(r['reduced_energy_fe'], '.3f')} / {_f(r['reduced_energy_theory'], '.3f')}"])
    return Table(header, out, [path])


@builder("tip-thresholds")
def tip_thresholds(opts) -> Table:
    """The pooled FE threshold per tip mesh (``inner/data/slab_tip_thresholds.json``)."""
    data = json.loads(TIP_THRESHOLDS.read_text())
    header = ["tip-mesh family", "branches", "`eps_c_fe`", "spread over the windows", "`eps_c_fe - eps_c` (inner)"]
    out = []
    for name, f in data["families"].items():
        out.append([f"`{name}`", str(f["n_branches"]), f"{f['eps_c_fe']:.8f}",
                    f"{f['spread'][0]:.8f} .. {f['spread'][1]:.8f}", f"{f['eps_c_fe'] - f['eps_c_inner']:+.2e}"])
    return Table(header, out, [TIP_THRESHOLDS])


# --- films on substrates --------------------------------------------------------------------

@builder("substrate-phase")
def substrate_phase(opts) -> Table:
    """The phase-diagram rows of ``sulcasym phase-diagram --json`` (``:file:`` under docs/data)."""
    path = DATA / opts.get("file", "substrate_phase_halfspace.json")
    data = json.loads(path.read_text())
    nature = {"pole": "indeterminate: a pole of `alpha` at `L*`", "range": "`L*` at the edge of the search range",
              "interior": ""}
    header = ["`R`", "first instability", "its strain", "critical wrinkling period", "`alpha(L*)`", "`L*` of the creases",
              "nature"]
    out = []
    for r in data["rows"]:
        wrinkle = "Biot (`L -> 0`)" if r["L_wrinkle"] is None else f"{r['L_wrinkle']:.2f}"
        note = nature.get(r["selection"], r["selection"])
        out.append([f"{r['R']:g}", r["first_instability"], f"{r['strain']:.4f}", wrinkle,
                    _f(r["alpha"], ".4g"), f"{r['L_star']:.4g}", r["nature"] + (f" ({note})" if note else "")])
    depth = "a half-space" if data["substrate_depth"] is None else f"a layer of depth {data['substrate_depth']:g} on a rigid base"
    caption = f"Film on {depth}: `R* = {data['R_star']:.4f}`, `eps_c = {data['eps_c']:.5f}`"
    return Table(header, out, [path], caption)


@builder("substrate-fe")
def substrate_fe(opts) -> Table:
    """The bilayer slab FE runs of ``docs/data/substrate_fe/*.json``."""
    files = sorted((DATA / "substrate_fe").glob("*.json"), key=lambda p: (-json.loads(p.read_text())["R"], p.name))
    header = ["`R`", "`D`", "`L`", "mesh (dofs)", "`alpha` theory", "`alpha_fe`, energy route", "direct fit",
              "`eps_c_fe` (energy route)"]
    out = []
    for p in files:
        d = json.loads(p.read_text())
        err = d["alpha_fe_energy"] / d["alpha_theory"] - 1
        out.append([f"{d['R']:g}", f"{d['D']:g}", f"{d['L']:g}", f"{'quick' if d['quick'] else 'full'} ({d['n_dofs']:,})",
                    f"{d['alpha_theory']:.4f}", f"{d['alpha_fe_energy']:.4f} +- {d['alpha_fe_energy_stderr']:.4f} "
                    f"(**{100 * err:+.1f}%**)", f"{d['alpha_fe']:.3f}", f"{d['eps_c_fe_energy']:.6f}"])
    return Table(header, out, files)


@builder("growth-fe")
def growth_fe(opts) -> Table:
    """The grown film's FE runs of ``docs/data/growth_fe/*.json`` (``validation/growth_fe.py``)."""
    records = {p: json.loads(p.read_text()) for p in (DATA / "growth_fe").glob("*.json")}
    files = sorted(records, key=lambda p: (-records[p]["substrate_modulus"], records[p]["L"]))
    header = ["`R`", "`L`", "first instability (FE)", "FE: `eps` (`g`)", "theory: `eps` (`g`)",
              "`alpha` theory", "`alpha_fe`, energy route", "direct fit", "`kappa_E`: theory, FE's cubic",
              "`alpha_fe`, cubic held at the theory's"]
    g = lambda e: f"{e:.6f} ({1 / (1 - e):.5f})"  # noqa: E731
    out = []
    for p in files:
        d = records[p]
        if d["first_instability"] == "wrinkle":
            fe, th = g(d["flat_instability_fe"]), g(d["wrinkling_theory"])
            rest = ["—"] * 5
            what = (f"wrinkle (theory: period {d['wrinkling_theory_period']:g}, "
                    f"`D` = {d['wrinkling_theory_depth']:.3f} there)")
        else:
            fe, th = g(d["eps_c_fe_energy"]), g(d["eps_c"])
            e, ed = d["alpha_fe_energy"] / d["alpha_theory"] - 1, d["alpha_fe"] / d["alpha_theory"] - 1
            ec = d["alpha_fe_constrained_energy"] / d["alpha_theory"] - 1
            rest = [f"{d['alpha_theory']:.4f}", f"{d['alpha_fe_energy']:.4f} (**{100 * e:+.1f}%**)",
                    f"{d['alpha_fe']:.4f} ({100 * ed:+.1f}%)",
                    f"{d['kappa_energy_route_theory']:.3f}, {d['kappa_fe_energy']:.3f}",
                    f"{d['alpha_fe_constrained_energy']:.4f} ({100 * ec:+.1f}%)"]
            what = "crease"
        out.append([f"{d['substrate_modulus']:g}", f"{d['L']:g}", what, fe, th, *rest])
    return Table(header, out, files)


# --- the inner constants (inner/data/inner_constants.json) ----------------------------------

def _inner():
    return json.loads(INNER_CONSTANTS.read_text())


@builder("inner-constants")
def inner_constants(opts) -> Table:
    """The cached constants with their uncertainties, beside the paper's values."""
    d = _inner()
    u = d["uncertainty"]
    paper = {"eps_c": "35.3%", "eps_c_energy": "", "a": "-1.17", "b": "+1.21", "tip_pressure_log_coefficient": "`p ~ log r`"}
    what = {"eps_c": "`eps_c` (branch fit)", "eps_c_energy": "`eps_c` (energy zero)", "a": "dipole `a`",
            "b": "quadrupole `b`", "tip_pressure_log_coefficient": "tip pressure `p ~ c ln r`: `c`"}
    digits = {"eps_c": 5, "eps_c_energy": 5, "a": 4, "b": 3, "tip_pressure_log_coefficient": 4}
    out = [[what[k], f"{d[k]:.{digits[k]}f} +- {u[k]:.{digits[k]}f}", paper[k]] for k in what]
    return Table(["constant", "`inner/data/inner_constants.json`", "paper"], out, [INNER_CONSTANTS])


@builder("inner-meshes")
def inner_meshes(opts) -> Table:
    d = _inner()
    header = ["`n_theta`", "ring ratio `q`", "rings", "`r_min`", "smallest element", "dofs", "`eps_c` (branch fit)",
              "`eps_c` (energy zero)", "`a`", "`b`", "`c`", "max penetration / `h`"]
    out = []
    for r in d["convergence"]:
        m = r["mesh"]
        out.append([str(m["n_theta"]), f"{m['ratio']:.3f}", str(m["n_rings"]), f"{m['r_min']:.0e}",
                    f"{m['min_element_size']:.1e}", f"{m['n_dofs']:,}",
                    f"{r['eps_c_branch']:.5f} +- {r['eps_c_branch_stderr']:.5f}",
                    f"{r['eps_c_energy']:.5f} +- {r['eps_c_energy_stderr']:.5f}", f"{r['a']:.4f}", f"{r['b']:.3f}",
                    f"{r['tip_pressure_log_coefficient']:.4f}", f"{r['max_penetration_over_h']:.1e}"])
    return Table(header, out, [INNER_CONSTANTS])


@builder("inner-branch")
def inner_branch(opts) -> Table:
    """The branch ``eps(h)`` and the energy-zero strain, per mesh, against the domain size."""
    d = _inner()
    rows = d["convergence"]
    hs = [p["h"] for p in rows[0]["branch"]]
    header = ["`h` (`R/h`)"] + [f"`eps`, `n_theta = {r['mesh']['n_theta']}`" for r in rows] + \
             [f"`eps_E`, `n_theta = {r['mesh']['n_theta']}`" for r in rows]
    out = []
    for i, h in enumerate(hs):
        out.append([f"{h:g} ({1 / h:.0f})"] + [f"{r['branch'][i]['eps']:.6f}" for r in rows]
                   + [f"{r['eps_energy_zero'][i]:.6f}" for r in rows])
    return Table(header, out, [INNER_CONSTANTS])


@builder("inner-image")
def inner_image(opts) -> Table:
    """The image (finite-domain) correction of the dipole on the finest mesh."""
    d = _inner()
    r = d["convergence"][-1]
    header = ["`R/h`", "`eps` (branch)", "`a_raw`", "`d0`", "`h_eff/h`", "`a_corrected`", "`eps_local`"]
    out = []
    for i, h in enumerate(r["energy_depths"]):
        ratio = 1.0 + r["a_energy_raw"][i] * r["image_d0"][i] * h
        out.append([f"{1 / h:.0f}", f"{r['branch'][i]['eps']:.6f}", f"{r['a_energy_raw'][i]:.4f}",
                    f"{r['image_d0'][i]:.4f}", f"{ratio:.5f}", f"{r['a_energy_corrected'][i]:.4f}",
                    f"{r['eps_local'][i]:.6f}"])
    caption = f"`n_theta = {r['mesh']['n_theta']}` ({r['mesh']['n_dofs']:,} dofs)"
    return Table(header, out, [INNER_CONSTANTS], caption)


@builder("inner-annuli")
def inner_annuli(opts) -> Table:
    """Reciprocity dipole and quadrupole by domain size and annulus, on the finest mesh."""
    d = _inner()
    r = d["convergence"][-1]
    header = ["`R/h`", "annulus (inner units)", "`a`", "`a` corrected", "`b`"]
    out = [[f"{m['R_over_h']:.0f}", f"{m['annulus'][0]:g}-{m['annulus'][1]:g}", f"{m['a']:.4f}",
            f"{m['a_corrected']:.4f}", f"{m['b']:+.3f}"] for m in r["multipoles"]]
    return Table(header, out, [INNER_CONSTANTS], f"`n_theta = {r['mesh']['n_theta']}`")


@builder("inner-quadrupole")
def inner_quadrupole(opts) -> Table:
    """The quadrupole's annulus integrals ``b(rho)`` and their extrapolation in ``rho``."""
    d = _inner()
    rows = d["convergence"]
    radii = sorted({a["rho"] for r in rows for q in r["quadrupole_extrapolation"] for a in q["annuli"]})
    header = ["`n_theta`", "`R/h`"] + [f"`rho = {x:g}`" for x in radii] + ["`b` (extrapolated)", "fit range"]
    out = []
    for r in rows:
        for q in r["quadrupole_extrapolation"]:
            by = {a["rho"]: a["b_corrected"] for a in q["annuli"]}
            out.append([str(r["mesh"]["n_theta"]), f"{q['R_over_h']:.0f}"]
                       + [f"{by[x]:+.3f}" if x in by else "" for x in radii] + [f"{q['b']:+.3f}", f"{q['b_fit_range']:.3f}"])
    return Table(header, out, [INNER_CONSTANTS])


@builder("inner-lsq")
def inner_lsq(opts) -> Table:
    """The least-squares multipole fits (degrees -3..3) on the finest mesh."""
    d = _inner()
    r = d["convergence"][-1]
    header = ["`R/h`", "annulus", "`a`", "`b`", "relative residual", "degree-0 coefficient", "image prediction `a d0 h/R`"]
    out = [[f"{1 / m['h']:.0f}", f"{m['annulus'][0]:g}-{m['annulus'][1]:g}", f"{m['a']:.4f}", f"{m['b']:+.3f}",
            f"{m['rel_residual']:.1e}", f"{m['d0_fit']:.4f}", f"{m['d0_image']:.4f}"] for m in r["lsq_fits"]]
    return Table(header, out, [INNER_CONSTANTS], f"`n_theta = {r['mesh']['n_theta']}`")


# --- the next-order study: the inner solver in prescribed far fields ------------------------

@builder("degree2-response")
def degree2_response(opts) -> Table:
    """Threshold shift in a degree-2 far field: ``k1`` and the quadrupole it implies."""
    files = sorted((DATA / "next_order").glob("degree2_*.json"))
    header = ["file", "disc radius `R`", "sectors", "arc field", "amplitude `S`", "`k1`", "`k2`", "`b` implied",
              "`b` implied, no `k2` term"]
    out = []
    for p in files:
        d = json.loads(p.read_text())
        if "fits" not in d:
            continue
        for s, fit in d["fits"].items():
            scale = d["b"] / d["predicted_slope"]
            out.append([f"`{p.name}`", f"{d['mesh'].get('R', 1.0):g}", str(d["mesh"]["n_theta"]),
                        "follows `eps`" if d.get("follow_eps") else "fixed at `eps_c`", s, f"{fit['k1']:+.4f}",
                        f"{fit['k2']:+.2f}", f"{fit['k1'] * scale:+.2f}", f"{fit['k1_linear_only'] * scale:+.2f}"])
    caption = "predicted `k1` for the inner `b`: " + f"{d['predicted_slope']:+.4f}"
    return Table(header, out, files, caption)


@builder("degree3-response")
def degree3_response(opts) -> Table:
    """The isolated sulcus in a degree-3 far field: the log slope and the crease's constant."""
    files = sorted((DATA / "next_order").glob("degree3_response*.json"))
    header = ["file", "arc", "sectors", "amplitude", "`c0`", "`c1`", "rms", "`c0` at the derived `c1`", "`kappa_3`"]
    out = []
    for p in files:
        d = json.loads(p.read_text())
        for s, fit in d["fits"].items():
            out.append([f"`{p.name}`", d.get("arc", "clamped"), str(d["n_theta"]), s, f"{fit['c0']:+.3f}",
                        f"{fit['c1']:+.3f}", f"{fit['rms']:.2f}", _f(fit.get("c0_at_derived_c1_h_in"), "+.3f"),
                        _f(fit.get("kappa3"), "+.3f")])
    return Table(header, out, files)


@builder("degree4-response")
def degree4_response(opts) -> Table:
    """The isolated sulcus in a degree-4 far field: the crease's constant ``lambda4``."""
    files = sorted((DATA / "next_order").glob("degree4_response*.json"))
    header = ["file", "arc", "amplitude", "lowest depth", "`lambda4` (`P` held)", "rms", "`P` fitted",
              "`lambda4` (`P` free)"]
    out = []
    for p in files:
        d = json.loads(p.read_text())
        arc = "clamped" if d.get("theta") == 0.0 else "transparent to the dipole"
        for s, fits in d["fits"].items():
            for fit in fits:
                out.append([f"`{p.name}`", arc, s, f"{fit['h_min']:g}", f"{fit['lambda4']:.2f}", f"{fit['rms']:.3f}",
                            f"{fit['P_fit']:+.3f}", f"{fit['lambda4_P_free']:.2f}"])
    d = json.loads(files[0].read_text())
    caption = f"`l4 = {d['l4']:+.3f}`; disc terms of the transparent arc: `P = {d['disc_terms']['P']:+.3f}`"
    return Table(header, out, files, caption)


# --- the theory's own numbers (computed by the package when the site is built) ---------------

NEXT_ORDER_CASES = [("sliding", 0.5, "one"), ("sliding", 1.0, "one"), ("sliding", 2.0, "one"), ("sliding", 3.0, "one"),
                    ("sliding", 4.29, "one"), ("sliding", 8.0, "one"), ("bonded", 2.0, "one"), ("bonded", 4.0, "one"),
                    ("free", 1.0, "one"), ("free", 1.0, "both"), ("free", 2.4, "one"), ("free", 2.4, "both")]


@builder("next-order-theory")
def next_order_theory(opts) -> Table:
    """``kappa`` and its parts for the cases of the study, computed by :func:`sulcasym.alpha`
    with the package's inner constants (the source is the package, not a data file)."""
    import sulcasym

    header = ["case", "`alpha`", "`R`", "`Mq`", "`kappa_depth`", "`kappa_quad`", "`kappa`", "`kappa_E`",
              "`kappa alpha h` at `h = 0.05`"]
    out = []
    for support, L, faces in NEXT_ORDER_CASES:
        n = sulcasym.alpha(L, support=support, faces=faces).next_order
        out.append([f"{support} `L = {L:g}`" + (f", {faces} face" + ("s" if faces == "both" else "")
                                                if support == "free" else ""),
                    f"{n.alpha:.4f}", f"{n.surface_shift:.3f}", f"{n.quadrupole_strain:.3f}", f"{n.kappa_depth:.3f}",
                    f"{n.kappa_quadrupole:.3f}", f"{n.kappa:.3f}", f"{n.kappa_energy_route:.3f}",
                    f"{n.kappa * n.alpha * 0.05:.2f}"])
    return Table(header, out, [INNER_CONSTANTS])


@builder("predictions")
def predictions(opts) -> Table:
    """The selected periods and the unsupported slab at ``L = 2.4``, computed by
    :func:`sulcasym.select_wavelength` and :func:`sulcasym.alpha` (the source is the package)."""
    import sulcasym

    c = sulcasym.load_cached_constants()
    lam = 1 - c.eps_c
    header = ["support", "pattern", "`L*` (reference)", "`L*` (Eulerian)", "`alpha`", "`Delta E~`", "onset"]
    out = []
    for support in ("sliding", "bonded"):
        w = sulcasym.select_wavelength(support)
        r = sulcasym.alpha(w.L, support=support)
        out.append([support, "one face", f"{w.L:.3f}", f"{lam * w.L:.3f}", f"{r.alpha:.3f}", f"{r.reduced_energy:.3f}",
                    "supercritical" if r.alpha > 0 else "subcritical"])
    for faces in ("one", "both"):
        r = sulcasym.alpha(2.4, support="free", faces=faces)
        out.append(["free (unsupported), `L = 2.4`", f"{faces} face" + ("s" if faces == "both" else ""),
                    "not selected", "", f"{r.alpha:.3f}", f"{r.reduced_energy:+.3f} (barrier)",
                    "supercritical" if r.alpha > 0 else "subcritical"])
    return Table(header, out, [INNER_CONSTANTS])


@builder("linear-thresholds")
def linear_thresholds(opts) -> Table:
    """Biot's threshold and the flexural buckling of the unsupported slab at ``L = 2.4``,
    computed by :mod:`outer` (the source is the package)."""
    from outer import Slab, buckling_strain, eps_biot

    b = buckling_strain(Slab("free"), 2.4)
    header = ["quantity", "sulcasym", "paper"]
    out = [["Biot's threshold `eps_B` (root of `z^3 + z^2 + 3z - 1`, `z = (1 - eps)^2`)", f"{eps_biot():.10f}",
            "45.3% (text), 43.5% (Fig. 1 caption): both misprints"],
           ["flexural buckling of an unsupported slab, `L = 2.4`", f"{b.eps:.10f}", "38.7%"],
           ["sliding or bonded slab", "no instability below `eps_B`", "none"]]
    return Table(header, out, [])


DEPTH_LIMIT_CASES = [("sliding", "one", [0.5, 1, 2, 3, 4.29, 8]), ("bonded", "one", [1, 2, 4, 8]),
                     ("free", "one", [1, 2, 2.4]), ("free", "both", [1, 2.4])]


@builder("depth-limit")
def depth_limit(opts) -> Table:
    """``h <= 0.05/|kappa alpha|`` per case, from :func:`sulcasym.alpha` (the source is the package)."""
    import sulcasym

    header = ["support", "faces", "`L`", "`h` up to"]
    out = []
    for support, faces, Ls in DEPTH_LIMIT_CASES:
        for L in Ls:
            n = sulcasym.alpha(L, support=support, faces=faces).next_order
            out.append([support, faces, f"{L:g}", f"{n.leading_order_depth_limit(0.05):.3f}"])
    return Table(header, out, [INNER_CONSTANTS])


# --- robustness -------------------------------------------------------------------------------

BAD_INPUTS = DATA / "bad_inputs.md"


@builder("bad-inputs")
def bad_inputs(opts) -> Table:
    """The bad-input table of ``python benchmarks/bad_inputs.py --markdown docs/data/bad_inputs.md``
    (its first table; the wall-time column is left out: it measures the machine, CPU seconds
    measure the command)."""
    from data_tables import markdown_tables

    header, rows = markdown_tables(BAD_INPUTS.read_text())[0]
    keep = [i for i, h in enumerate(header) if h != "wall s"]
    return Table([header[i] for i in keep], [[r[i] for i in keep if i < len(r)] for r in rows], [BAD_INPUTS])


FUZZ_CLI = DATA / "fuzz_cli.json"


def _fuzz() -> dict:
    return json.loads(FUZZ_CLI.read_text())


@builder("fuzz-outcomes")
def fuzz_outcomes(opts) -> Table:
    """Examples of ``python benchmarks/fuzz_cli.py`` by command and exit status."""
    d = _fuzz()
    statuses = sorted({s for c in d["outcomes"].values() for s in c}, key=int)
    rows = [[f"`{c}`", *[str(n.get(s, 0)) for s in statuses], str(sum(n.values()))]
            for c, n in sorted(d["outcomes"].items())]
    total = [str(sum(int(n.get(s, 0)) for n in d["outcomes"].values())) for s in statuses]
    rows.append(["all", *total, str(d["examples"])])
    return Table(["command", *[f"exit {s}" for s in statuses], "examples"], rows, [FUZZ_CLI],
                 f"{d['examples']} generated argument vectors, every property held "
                 f"(`{d['provenance']['command']}`, sulcasym {d['provenance']['version']})")


@builder("fuzz-regressions")
def fuzz_regressions(opts) -> Table:
    """The regression cases kept in ``tests/cli/test_fuzz.py``, with what went wrong."""
    d = _fuzz()
    rows = [[f"`sulcasym {' '.join(a if a else repr(a) for a in r['argv'])}`", str(r["status"]), r["reason"]]
            for r in d["regressions"]]
    return Table(["command line", "exit now", "what the fuzzer found"], rows, [FUZZ_CLI])


THEORY_SPEED = DATA / "theory_speed.json"


@builder("theory-speed")
def theory_speed(opts) -> Table:
    """``python benchmarks/theory_speed.py OTHER --out docs/data/theory_speed.json``: the
    median wall time of each theory command, this tree and the one before, and the median of
    the pair-by-pair ratios."""
    d = json.loads(THEORY_SPEED.read_text())
    rows = [[f"`{r['command']}`", f"{r['this_s']:.2f}", f"{r['other_s']:.2f}", f"{r['ratio']:.2f}"]
            for r in d["rows"]]
    return Table(["command", "wall s", "before, wall s", "ratio"], rows, [THEORY_SPEED],
                 f"medians of {d['runs']} interleaved pairs ({d['provenance']['command']})")


BRANCH_CHOICES = DATA / "branch_choices.json"


@builder("branch-choices")
def branch_choices(opts) -> Table:
    """``python benchmarks/branch_choices.py --json docs/data/branch_choices.json``: one
    full-resolution branch with each choice of the continuation undone in turn."""
    import statistics

    d = json.loads(BRANCH_CHOICES.read_text())
    names = list(dict.fromkeys(r["variant"] for r in d["runs"]))
    cpu = {n: statistics.median(r["cpu"] for r in d["runs"] if r["variant"] == n) for n in names}
    first = {n: next(r for r in d["runs"] if r["variant"] == n) for n in names}
    base = first["as is"]
    rows = [[n, f"{cpu[n]:.1f}", f"{cpu[n] / cpu['as is']:.2f}", str(first[n]["points"]),
             str(first[n]["iterations"]), str(first[n]["branch_iterations"]),
             f"{first[n]['alpha_fe'] / base['alpha_fe'] - 1:+.1e}",
             f"{first[n]['alpha_fe_energy'] / base['alpha_fe_energy'] - 1:+.1e}"] for n in names]
    s = d["spec"]
    return Table(["variant", "CPU s", "ratio", "branch points", "Newton iterates (all)", "steps (kept points)",
                  "change of `alpha_fe`", "of `alpha_fe_energy`"], rows, [BRANCH_CHOICES],
                 f"{s['support']} slab, L = {s['L']:g}, {'quick' if s['quick'] else 'full resolution'}; "
                 f"medians of two interleaved runs (`{d['provenance']['command']}`, {d['provenance']['commit']}, "
                 f"{d['provenance']['date']})")


FE_SPEED = DATA / "fe_speed.json"


@builder("fe-speed")
def fe_speed(opts) -> Table:
    """``python benchmarks/fe_speed.py OTHER --out docs/data/fe_speed.json``: the two
    full-resolution branches, this tree against the one before (medians of two interleaved
    pairs), with the changes that must stay small."""
    d = json.loads(FE_SPEED.read_text())
    rows = [[r["branch"], f"{r['cpu_this']:.1f}", f"{r['cpu_other']:.1f}", f"{r['cpu_ratio']:.2f}",
             f"{r['wall_ratio']:.2f}", f"{r['points_this']} / {r['points_other']}", f"{r['d_alpha_fe']:+.1e}",
             f"{r['d_alpha_fe_energy']:+.1e}", f"{r['d_kappa_fe']:+.1e} / {r['kappa_fe_spread_width']:.1e}",
             f"{r['stderr_ratio']:.2f} / {r['energy_stderr_ratio']:.2f}"] for r in d["branches"]]
    p = d["provenance"]
    return Table(["branch", "CPU s", "before, CPU s", "CPU ratio", "wall ratio", "points (before)",
                  "change of `alpha_fe`", "of `alpha_fe_energy`", "of `kappa_fe` / its spread",
                  "stderr ratios (direct / energy)"], rows, [FE_SPEED],
                 f"`{p['command']}`: this tree {p['this']}, before {p['other']}, {p['date']}")


@builder("fe-sweep")
def fe_sweep(opts) -> Table:
    """The Fig. 1c sweep of ``python benchmarks/fe_speed.py OTHER --sweep --out
    docs/data/fe_speed.json``: its wall time and the largest change of each column against the
    stored table, period by period."""
    d = json.loads(FE_SPEED.read_text())
    w = d["sweep"]
    rows = [[key, f"{v['largest']:.1e}", f"{v['at'][0]}, L = {v['at'][1]:g}"] for key, v in w["largest_change"].items()]
    return Table(["column", "largest change (relative; `eps_c_fe_energy`: absolute)", "at"], rows, [FE_SPEED],
                 f"{w['tasks']} tasks ({w['failed']} failed) in {w['wall_this']:.0f} s of wall time on {w['workers']} "
                 f"workers, against `{w['against']}`")


LINEAR_CROSSCHECK = DATA / "linear_fe_crosscheck.json"


@builder("linear-crosscheck")
def linear_crosscheck(opts) -> Table:
    """``python validation/linear_fe_crosscheck.py --json docs/data/linear_fe_crosscheck.json``:
    the regular surface strain of a unit dipole, spectral against linear FE, per case."""
    d = json.loads(LINEAR_CROSSCHECK.read_text())
    rows = [[c["support"], f"{c['eps']:g}", f"{c['L']:g}", f"{c['spectral']:+.10f}",
             f"{c['levels'][0]}-{c['levels'][-1]}", f"{c['rel_error'][-1]:.1e}", f"{c['rate']:.2f}",
             f"{c['rel_error_point'][-1]:.1e}", f"{c['rate_point']:.2f}"] for c in d["cases"]]
    return Table(["support", "eps", "L", "spectral u11_reg", "elements across", "FE rel. error (finest)",
                  "rate", "point value rel. error", "rate"], rows, [LINEAR_CROSSCHECK],
                 f"`{d['provenance']['command']}`")


SLAB_MESHES = DATA / "slab_L2_meshes"


@builder("slab-meshes")
def slab_meshes(opts) -> Table:
    """The sliding slab at ``L = 2`` on four meshes: the records of ``python
    validation/slab_alpha.py --support sliding --L 2 [--quick] [--n-seg N] [--r-min R] --out
    docs/data/slab_L2_meshes/NAME`` (one folder per mesh, in the order of ``opts['cases']``)."""
    names = (opts.get("cases") or "n8 n12 quick ring").split()
    files, rows = [], []
    for name in names:
        f = next((SLAB_MESHES / name).glob("*.json"))
        files.append(f)
        r = json.loads(f.read_text())
        m = r["mesh"]
        label = f"{'--quick' if r['quick'] else 'full'}, n_seg = {m['n_seg']}, r_min = {m['r_min']:g}"
        th = r["alpha_theory"]
        rows.append([label, f"{r['n_dofs']:,}", f"{r['smallest_element']:.1e}",
                     f"{r['alpha_fe']:.3f} ({100 * (r['alpha_fe'] / th - 1):+.1f}%)",
                     f"{r['alpha_fe_energy']:.3f} ({100 * (r['alpha_fe_energy'] / th - 1):+.1f}%)",
                     f"{th:.3f}", f"{r['eps_c_fe']:.6f} / {r['eps_c_fe_energy']:.6f}",
                     f"{r['reduced_energy_fe']:.3f} / {r['reduced_energy_theory']:.3f}"])
    return Table(["mesh", "dofs", "smallest element", "`alpha_fe` (direct)", "`alpha_fe_energy`", "theory",
                  "`eps_c_fe`: direct / energy route", "`Delta E~` FE / theory"], rows, files)
