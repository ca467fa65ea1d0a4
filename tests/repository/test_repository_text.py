"""The repository's text describes what is, not how it came about, and names no machine.

Two rules over the files git tracks (and the new files it would track: ``git ls-files
--cached --others --exclude-standard``), text files only:

1. No absolute path of a machine (under a home, root, work, temporary or user directory, or a
   Windows user folder) in any file: provenance names the command and the path in the
   repository, so a result can be made again on another machine.
2. The documentation (``README.md``, ``docs/**/*.md``) tells no history of its own making: no
   dated entries, no rounds or sessions, no first person, no load of the machine. The data files
   under ``docs/data/`` may date themselves (their provenance: when a file was written and by
   which commit), nothing else. Rounds and sessions are refused in every tracked file.

Each exception below is listed with its reason.
"""

import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

# absolute paths: a root folder of machine-specific trees, then at least one path character
_DIRS = "|".join(["home", "root", "work", "tmp", "Users", "mnt", "scratch", "var/folders"])
ABSOLUTE_PATH = re.compile(r"(?<![\w.~/\\-])/(?:" + _DIRS + r")/[\w.~-]+"
                           + r"|\b[A-Za-z]:\\+Users\\+[\w.-]+")

DATE = re.compile(r"\b20\d\d-[01]\d-[0-3]\d\b")
ROUND = re.compile(r"\b(?:first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|\d+(?:st|nd|rd|th))"
                   r" rounds?\b|\brounds? \d+\b|\bthis round\b", re.I)
SESSION = re.compile(r"\bsessions?\b", re.I)
FIRST_PERSON = re.compile(r"\b(?:we|our|ours|ourselves|us)\b|\bI (?:am|have|had|was|did|found|ran|measured|think|"
                          r"used|tried|will|would|could|checked|wrote)\b", re.I)
MACHINE_LOAD = re.compile(r"\bload average\b|\bthis machine\b|\bthe shared machine\b|\bidle machine\b", re.I)

#: (path, pattern name): why the file may contain it
EXCEPTIONS = {
    ("benchmarks/speed_pairs.sh", "round"): "its rounds are the repetitions of one benchmark run, not history",
    ("tests/repository/test_repository_text.py", "round"): "this file states the rules and tests them on examples",
    ("tests/repository/test_repository_text.py", "session"): "this file states the rules and tests them on examples",
}


def _tracked_text_files() -> list[str]:
    try:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"], cwd=ROOT,
                             capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    files = []
    for name in sorted(set(out.decode().split("\0")) - {""}):
        path = ROOT / name
        if not path.is_file():  # deleted in the work tree, not yet in the index
            continue
        data = path.read_bytes()
        if b"\0" in data[:8192]:
            continue
        try:
            data.decode("utf-8")
        except UnicodeDecodeError:
            continue
        files.append(name)
    return files


def _hits(pattern, text: str) -> list[str]:
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        out += [f"{i}: {m.group(0)!r}" for m in pattern.finditer(line)]
    return out


def _check(files, rules) -> dict:
    bad = {}
    for name in files:
        text = (ROOT / name).read_text(encoding="utf-8")
        for label, pattern in rules:
            if (name, label) in EXCEPTIONS:
                continue
            hits = _hits(pattern, text)
            if hits:
                bad[f"{name} ({label})"] = hits[:5]
    return bad


def _is_doc(name: str) -> bool:
    return name == "README.md" or (name.startswith("docs/") and name.endswith(".md"))


def test_no_machine_paths():
    # reason: a path of one machine cannot be followed on another; the provenance of a result
    # is its command and the repository path of its data
    bad = _check(_tracked_text_files(), [("absolute path", ABSOLUTE_PATH)])
    assert not bad, bad


def test_documentation_tells_no_history():
    # reason: docs say what is and how to use it; the history of how a number was found is in git
    docs = [n for n in _tracked_text_files() if _is_doc(n)]
    assert "README.md" in docs and any(n.startswith("docs/") for n in docs)
    rules = [("round", ROUND), ("session", SESSION), ("first person", FIRST_PERSON), ("machine load", MACHINE_LOAD)]
    bad = _check(docs, rules)
    # dates: allowed in the data files' provenance (docs/data/), nowhere else in the documentation
    bad.update(_check([n for n in docs if not n.startswith("docs/data/")], [("date", DATE)]))
    assert not bad, bad


def test_no_rounds_or_sessions_anywhere():
    # reason: "the fifth round", "this session" describe the making of a file, in code as in prose
    bad = _check(_tracked_text_files(), [("round", ROUND), ("session", SESSION)])
    assert not bad, bad


@pytest.mark.parametrize("text, rule", [
    ("written to /" + "home/me/runs/x.json", ABSOLUTE_PATH), ("C:\\" + "Users\\me\\x", ABSOLUTE_PATH),
    ("the store /" + "work/fe/k16", ABSOLUTE_PATH), ("measured 2026-" + "12-20", DATE),
    ("in the fifth " + "round", ROUND), ("this " + "session", SESSION), ("w" + "e found", FIRST_PERSON),
    ("lo" + "ad average 20", MACHINE_LOAD)])
def test_the_rules_catch_what_they_are_for(text, rule):
    # reason: a rule that matches nothing would let every file pass
    assert rule.search(text)


@pytest.mark.parametrize("text", ["runs/sweep-fig1c/results", "tempfile.mkdtemp()", "/proc/x/y", "/usr/bin/time",
                                  "TMP/a_pos.json", "c1 = 2 a I / m", "docs/data/fig1c_sweep.csv", "a status"])
def test_the_rules_leave_repository_text_alone(text):
    # reason: repository paths, maths and ordinary words are not history or machine paths
    for rule in (ABSOLUTE_PATH, DATE, ROUND, SESSION, FIRST_PERSON, MACHINE_LOAD):
        assert not rule.search(text), (text, rule.pattern)
