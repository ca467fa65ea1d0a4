"""The bad-input table: every command fed what a new user or a QA engineer would.

Each row runs one command line (``python -m sulcasym ...``, in a fresh process) or one library
call, and records the exit status (for library calls: the exception, or the value returned),
the stderr line, whether a traceback was printed, and the cost. A row passes when the status is
the expected one (2 for bad input, 0 for a correct answer, 130 for Ctrl-C), stderr has at most
one line (progress lines of ``simulate`` and ``-v`` log lines aside) and no traceback, and the
child used under 10 s of CPU. CPU seconds (user + sys, from ``wait4``) do not depend on how
busy the shared machine is; wall seconds are reported too, and a row still running after
``--timeout`` wall seconds is killed and counts as a hang. Prints a Markdown table and a
summary line; the exit status is the number of failing rows.

Run: ``python benchmarks/bad_inputs.py [--markdown FILE] [--timeout 120]``
(about a minute on an idle 2-core machine; rows run two at a time).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

SULCASYM = [sys.executable, "-m", "sulcasym"]
CPU_LIMIT = 10.0  # seconds of CPU per row (load-independent; wall time is reported too)
def _default_sigint():
    """In the child: Ctrl-C acts (a shell starts background jobs with SIGINT ignored, and
    Python then installs no KeyboardInterrupt handler)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


ENV = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")


def _files(d: Path) -> dict:
    """Cache files with one defect each, an existing plain file, and a good copy."""
    from inner import cache

    good = json.loads(cache.default_path().read_text())
    variants = {
        "a_pos": {**good, "a": 1.058}, "a_true": {**good, "a": True},
        "a_tiny": {**good, "a": -1e-9}, "a_str": {**good, "a": "-1.058"},
        "eps_str": {**good, "eps_c": "0.35"}, "eps_nan": {**good, "eps_c": math.nan},
        "eps_big": {**good, "eps_c": 0.5}, "no_a": {k: v for k, v in good.items() if k != "a"},
        "unc_neg": {**good, "uncertainty": {**good["uncertainty"], "a": -1.0}},
        "good": good,
    }
    paths = {}
    for name, data in variants.items():
        p = d / f"{name}.json"
        p.write_text(json.dumps(data))
        paths[name] = str(p)
    (d / "a_inf.json").write_text(json.dumps({**good, "a": -math.inf}))  # -Infinity
    paths["a_inf"] = str(d / "a_inf.json")
    text = json.dumps(good)
    (d / "truncated.json").write_text(text[: len(text) // 2])
    paths["truncated"] = str(d / "truncated.json")
    (d / "list.json").write_text("[1, 2]")
    paths["list"] = str(d / "list.json")
    (d / "existing").write_text("a file, not a folder\n")
    paths["existing"] = str(d / "existing")
    paths["d"] = str(d)
    return paths


def cli_rows(f: dict) -> list[tuple]:
    """``(label, argv, expected status, how)``; ``how``: None, ``'sigint:T'`` (Ctrl-C after T
    seconds) or ``'head'`` (the reader closes the pipe after one line)."""
    d = f["d"]
    S = "--support"
    return [
        # wrong numbers, silently (now refused or correct)
        ("cache dipole a > 0", ["wavelength", S, "sliding", "--constants", f["a_pos"]], 2, None),
        ("cache dipole a = true", ["wavelength", S, "sliding", "--constants", f["a_true"]], 2, None),
        ("cache dipole a = -1e-9", ["wavelength", S, "sliding", "--constants", f["a_tiny"]], 2, None),
        ("cache dipole a = -inf", ["wavelength", S, "sliding", "--constants", f["a_inf"]], 2, None),
        ("cache a as a string", ["alpha", S, "sliding", "--L", "2", "--constants", f["a_str"]], 2, None),
        ("cache eps_c as a string", ["alpha", S, "sliding", "--L", "2", "--constants", f["eps_str"]], 2, None),
        ("cache eps_c = NaN (inner)", ["inner", "--out", f["eps_nan"]], 2, None),
        ("cache eps_c > eps_B (inner)", ["inner", "--out", f["eps_big"]], 2, None),
        ("cache negative uncertainty", ["inner", "--out", f["unc_neg"]], 2, None),
        ("simulate --a > 0", ["simulate", S, "sliding", "--L", "2", "--a", "1", "--out", d + "/s1"], 2, None),
        ("simulate --a -1e-9", ["simulate", S, "sliding", "--L", "2", "--a", "-1e-9", "--out", d + "/s1"], 2, None),
        ("simulate --eps-c 0.9", ["simulate", S, "sliding", "--L", "2", "--eps-c", "0.9", "--out", d + "/s1"], 2, None),
        ("simulate --l-r -1", ["simulate", S, "sliding", "--L", "2", "--l-r", "-1", "--out", d + "/s1"], 2, None),
        ("simulate --l-r nan", ["simulate", S, "sliding", "--L", "2", "--l-r", "nan", "--out", d + "/s1"], 2, None),
        ("thresholds free L = 1e5", ["thresholds", S, "free", "--L", "1e5"], 2, None),
        ("thresholds free L = 1e4", ["thresholds", S, "free", "--L", "1e4"], 2, None),
        ("thresholds free L = 1e3 (Euler 3.290e-6)", ["thresholds", S, "free", "--L", "1e3"], 0, None),
        ("thresholds sliding L = 1e12", ["thresholds", S, "sliding", "--L", "1e12"], 2, None),
        ("plot free --L-max 2.7 (pole at 1.76)", ["plot", "alpha", S, "free", "--L-max", "2.7",
                                                  "--points", "40", "--out", d + "/p.png"], 0, None),
        # hangs (now refused)
        ("alpha sliding L = 1e12", ["alpha", S, "sliding", "--L", "1e12"], 2, None),
        ("alpha free L = 1e5", ["alpha", S, "free", "--L", "1e5"], 2, None),
        ("alpha sliding L = 1e3 (largest)", ["alpha", S, "sliding", "--L", "1e3"], 0, None),
        ("alpha free L = 1e3", ["alpha", S, "free", "--L", "1e3"], 2, None),
        ("plot --L-max 1e12", ["plot", "alpha", S, "sliding", "--L-max", "1e12", "--out", d + "/p.png"], 2, None),
        ("plot --points 100000", ["plot", "alpha", S, "sliding", "--points", "100000", "--out", d + "/p.png"], 2, None),
        ("simulate --L 1e-12", ["simulate", S, "sliding", "--L", "1e-12", "--quick", "--out", d + "/s1"], 2, None),
        ("simulate --L 100", ["simulate", S, "sliding", "--L", "100", "--quick", "--out", d + "/s1"], 2, None),
        # tracebacks (now one line)
        ("truncated cache", ["alpha", S, "sliding", "--L", "2", "--constants", f["truncated"]], 2, None),
        ("cache without a", ["wavelength", S, "sliding", "--constants", f["no_a"]], 2, None),
        ("cache is a JSON list", ["alpha", S, "sliding", "--L", "2", "--constants", f["list"]], 2, None),
        ("missing --constants file", ["alpha", S, "sliding", "--L", "2", "--constants", d + "/none.json"], 2, None),
        ("simulate --out an existing file", ["simulate", S, "sliding", "--L", "2", "--quick", "--out", f["existing"]], 2, None),
        ("simulate --out unwritable parent", ["simulate", S, "sliding", "--L", "2", "--quick", "--out", "/proc/x/y"], 2, None),
        ("inner --recompute --out unwritable", ["inner", "--recompute", "--quick", "--out", "/proc/x/c.json"], 2, None),
        ("plot --out x.txt", ["plot", "alpha", S, "sliding", "--out", d + "/x.txt"], 2, None),
        ("plot --out missing parent", ["plot", "alpha", S, "sliding", "--out", d + "/no/x.png"], 2, None),
        ("plot --points 0", ["plot", "alpha", S, "sliding", "--points", "0", "--out", d + "/p.png"], 2, None),
        ("plot --L-min > --L-max", ["plot", "alpha", S, "sliding", "--L-min", "5", "--L-max", "1", "--out", d + "/p.png"], 2, None),
        ("alpha --L 1e-160", ["alpha", S, "sliding", "--L", "1e-160"], 2, None),
        ("alpha --L nan", ["alpha", S, "sliding", "--L", "nan"], 2, None),
        ("alpha --L inf", ["alpha", S, "sliding", "--L", "inf"], 2, None),
        ("alpha --L abc", ["alpha", S, "sliding", "--L", "abc"], 2, None),
        ("alpha --L -2 --json", ["alpha", S, "sliding", "--L", "-2", "--json"], 2, None),
        ("thresholds --L 0", ["thresholds", S, "free", "--L", "0"], 2, None),
        ("unknown support", ["thresholds", S, "glued", "--L", "1"], 2, None),
        ("both faces on a sliding slab", ["alpha", S, "sliding", "--faces", "both", "--L", "2"], 2, None),
        ("Ctrl-C on alpha", ["alpha", S, "sliding", "-v", "--L"] + [str(x) for x in range(100, 1000, 10)], 130, "sigint:1"),
        ("Ctrl-C on simulate", ["simulate", S, "sliding", "--L", "2", "--quick", "--out", d + "/s2"], 130, "sigint:3"),
        ("alpha --csv | head -1", ["alpha", S, "sliding", "--csv", "--L"] + [str(x) for x in range(1, 200)], 0, "head"),
        # unclear (now said)
        ("alpha free L = 3", ["alpha", S, "free", "--L", "3"], 2, None),
        ("plot free (default --L-max 8)", ["plot", "alpha", S, "free", "--out", d + "/p.png"], 2, None),
        ("wavelength free", ["wavelength", S, "free"], 2, None),
        ("wavelength --L-min 5 --L-max 1", ["wavelength", S, "sliding", "--L-min", "5", "--L-max", "1"], 2, None),
        ("-v after the subcommand", ["thresholds", S, "bonded", "--L", "2", "-v"], 0, None),
        ("inner --quick without --recompute", ["inner", "--quick"], 2, None),
        ("inner --out FILE (prints that file)", ["inner", "--out", f["good"]], 0, None),
        ("--L 2 --L 3", ["alpha", S, "sliding", "--L", "2", "--L", "3"], 2, None),
        ("--support twice", ["thresholds", S, "free", S, "bonded", "--L", "2"], 2, None),
        ("--json on a usage error", ["thresholds", S, "free", "--L", "x", "--json"], 2, None),
    ]


def run_cli(row, timeout: float) -> dict:
    """Run one row; CPU seconds (user + sys of the child, from ``wait4``) are the measure of
    cost that does not depend on the machine's load; wall seconds past ``timeout`` mean a
    hang (the child is killed)."""
    label, argv, expect, how = row
    t0 = time.perf_counter()
    p = subprocess.Popen(SULCASYM + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=ENV,
                         preexec_fn=_default_sigint)
    got = {"out": [], "err": []}
    ready = threading.Event()

    def read(stream, key, first_only=False):
        for line in stream:
            got[key].append(line)
            if key == "err" and ("started:" in line or line.startswith("[simulate")):
                ready.set()
            if first_only:
                stream.close()
                return

    readers = [threading.Thread(target=read, args=(p.stdout, "out", how == "head")),
               threading.Thread(target=read, args=(p.stderr, "err"))]
    for t in readers:
        t.start()
    killer = threading.Timer(timeout, p.kill)
    killer.start()
    if how and how.startswith("sigint"):
        if ready.wait(timeout):  # Ctrl-C once the command runs (after its imports)
            time.sleep(float(how.split(":")[1]))
            p.send_signal(signal.SIGINT)
    _, status, usage = os.wait4(p.pid, 0)
    killer.cancel()
    p.returncode = os.waitstatus_to_exitcode(status)
    for t in readers:
        t.join()
    seconds = time.perf_counter() - t0
    cpu = usage.ru_utime + usage.ru_stime
    hung = seconds >= timeout
    rc = "killed (hang)" if hung else p.returncode
    out, err = "".join(got["out"]), "".join(got["err"])
    lines = [ln for ln in err.splitlines() if not ln.startswith(("[simulate", "INFO "))]
    note = ""
    if "--json" in argv and rc == 2:
        try:
            obj = json.loads(out)
            note = f"stdout JSON parameter={obj['parameter']!r}"
        except (ValueError, KeyError):
            note = "stdout: no JSON error object"
    if how == "head":
        note = f"first line: {out.strip()}"
    if label.startswith("thresholds free L = 1e3") and rc == 0:
        note = out.strip().splitlines()[-1]
    ok = (rc == expect and "Traceback" not in err and cpu < CPU_LIMIT and len(lines) <= 1
          and not note.startswith("stdout: no"))
    return {"label": label, "command": "sulcasym " + " ".join(argv[:9]) + (" ..." if len(argv) > 9 else ""),
            "expect": expect, "status": rc, "message": (lines[0] if lines else "") + (f" [{note}]" if note else ""),
            "traceback": "Traceback" in err, "n_stderr_lines": len(lines), "seconds": seconds,
            "cpu": cpu, "ok": ok}


def api_rows() -> list[tuple]:
    """``(label, callable, expect)``: expect ``'ParameterError'`` or a check of the value."""
    import numpy as np

    from outer.modes import Slab
    from outer.thresholds import buckling_strain, check_flat_stable
    from sulcasym.constants import InnerConstants
    from sulcasym.theory import alpha, alpha_curve, longest_stable_period, select_wavelength

    c = InnerConstants(0.3525, -1.058)
    euler = np.pi**2 / 3e6  # pi^2 / (3 L^2) at L = 1e3
    return [
        ("InnerConstants(a=+1.058)", lambda: InnerConstants(0.35, 1.058), "ParameterError"),
        ("InnerConstants(a=True)", lambda: InnerConstants(0.35, True), "ParameterError"),
        ("InnerConstants(a=-1e-9)", lambda: InnerConstants(0.35, -1e-9), "ParameterError"),
        ("InnerConstants(a=-inf)", lambda: InnerConstants(0.35, -math.inf), "ParameterError"),
        ("InnerConstants(eps_c='0.35')", lambda: InnerConstants("0.35", -1.0), "ParameterError"),
        ("alpha(True)", lambda: alpha(True, constants=c), "ParameterError"),
        ("alpha(2.0, constants={'eps_c':..})", lambda: alpha(2.0, constants={"eps_c": 0.35}), "ParameterError"),
        ("alpha_curve('23')", lambda: alpha_curve("23", constants=c), "ParameterError"),
        ("alpha_curve([])", lambda: alpha_curve([], constants=c), "ParameterError"),
        ("select_wavelength(n_grid=1)", lambda: select_wavelength(constants=c, n_grid=1), "ParameterError"),
        ("select_wavelength(n_grid=2.5)", lambda: select_wavelength(constants=c, n_grid=2.5), "ParameterError"),
        ("longest_stable_period('free', 0.9)", lambda: longest_stable_period("free", 0.9), "ParameterError"),
        ("longest_stable_period('free', 1e-12)", lambda: longest_stable_period("free", 1e-12),
         lambda v: v == math.inf),
        ("check_flat_stable(eps=-1)", lambda: check_flat_stable(Slab("free"), -1, 2.0), "ParameterError"),
        ("buckling_strain(n_max=0)", lambda: buckling_strain(Slab("free"), 2.4, n_max=0), "ParameterError"),
        ("buckling_strain(free, L=1e3) ~ pi^2/(3 L^2)", lambda: buckling_strain(Slab("free"), 1e3).eps,
         lambda v: abs(v / euler - 1) < 1e-3),
    ]


def run_api(row) -> dict:
    label, call, expect = row
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        v = call()
        got, msg = "returned", repr(v)[:80]
        ok = callable(expect) and bool(expect(v))
    except Exception as exc:  # noqa: BLE001 -- the table records whatever happens
        got, msg = type(exc).__name__, str(exc)
        ok = got == expect
    return {"label": label, "command": label, "expect": expect if isinstance(expect, str) else "value",
            "status": got, "message": msg, "traceback": False, "n_stderr_lines": 0,
            "seconds": time.perf_counter() - t0, "cpu": time.process_time() - c0, "ok": ok}


def markdown(rows) -> str:
    out = ["| # | case | command / call | status (expected) | CPU s | wall s | message (stderr: its one line) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for i, r in enumerate(rows, 1):
        msg = r["message"].replace("|", "\\|")
        if len(msg) > 260:
            msg = msg[:257] + "..."
        flag = "" if r["ok"] else " **FAIL**"
        out.append(f"| {i} | {r['label']} | `{r['command']}` | {r['status']} ({r['expect']}){flag} | "
                   f"{r['cpu']:.1f} | {r['seconds']:.1f} | {msg} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", help="also write the table to this file")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="wall seconds after which a row counts as hung (the machine is shared)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        files = _files(Path(tmp))
        with ThreadPoolExecutor(a.jobs) as pool:
            cli = list(pool.map(lambda r: run_cli(r, a.timeout), cli_rows(files)))
        s2 = Path(tmp) / "s2"
        partial = ""
        if (s2 / "result.json").exists():
            from sulcasym.fe.run_files import load_run

            run = load_run(s2)
            partial = (f"row \"Ctrl-C on simulate\": result.json status = {run['status']!r}, "
                       f"{len(run['branch'])} branch points (the interrupt came during nucleation)")
        for r in cli:  # the temporary folder as TMP: the table names no path of the machine
            r["command"], r["message"] = (r[k].replace(tmp, "TMP") for k in ("command", "message"))
    api = [run_api(r) for r in api_rows()]
    rows = cli + api
    table = markdown(rows)
    n_bad = sum(not r["ok"] for r in rows)
    summary = (f"{len(rows)} rows: {len(rows) - n_bad} as expected, {n_bad} not; "
               f"tracebacks: {sum(r['traceback'] for r in rows)}; "
               f"multi-line stderr: {sum(r['n_stderr_lines'] > 1 for r in rows)}; "
               f"most CPU {max(r['cpu'] for r in rows):.1f} s (limit {CPU_LIMIT:g}), longest wall "
               f"{max(r['seconds'] for r in rows):.1f} s")
    print(table)
    print()
    print(summary)
    if partial:
        print(partial)
    if a.markdown:
        head = "Output of `python benchmarks/bad_inputs.py --markdown FILE`.\n\n"
        Path(a.markdown).write_text(head + table + "\n\n" + summary + "\n" + (partial + "\n" if partial else ""))
    return n_bad


if __name__ == "__main__":
    sys.exit(main())
