"""The README is the front door: its Python example runs and prints what it says, its set-up is
the two ``bash`` blocks ``.ci/run`` executes, and it stays short. Every ``sulcasym`` command line
quoted in the README or a documentation page names a subcommand and options that exist."""

import doctest
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def _fences(text: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_readme_example_runs():
    # reason: the example is documentation a user copies; doctest compares every printed line
    # (rounded to three digits, so round-off in the last places cannot fail it)
    examples = [b for b in _fences(README.read_text(), "python") if ">>>" in b]
    assert examples, "README.md has no ```python block with >>> lines"
    for i, block in enumerate(examples):
        test = doctest.DocTestParser().get_doctest(block, {}, f"README.md example {i + 1}", str(README), 0)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
        runner.run(test)
        result = runner.summarize(verbose=False)
        assert result.attempted > 0 and result.failed == 0, result


def test_readme_shape():
    # reason: issue 25's bounds (at most 150 lines, none over 160 characters); .ci/run takes the
    # first two ```bash blocks as install + main job and tests, so there must be exactly two and
    # they must say those things
    text = README.read_text()
    lines = text.splitlines()
    assert len(lines) <= 150, len(lines)
    long = [(i + 1, len(s)) for i, s in enumerate(lines) if len(s) > 160]
    assert not long, long
    blocks = _fences(text, "bash")
    assert len(blocks) == 2, f"{len(blocks)} ```bash blocks (.ci/run runs the first two)"
    install, tests = blocks
    assert 'pip install -e ".[test]"' in install and re.search(r"^sulcasym \w", install, flags=re.M)
    assert tests.strip().startswith("python -m pytest")
    assert "paper" not in text or "PRL 109, 025701, 2012" in text


def _subcommands() -> dict[str, set[str]]:
    import argparse

    from sulcasym.cli import build_parser

    parser = build_parser()
    glob = {s for a in parser._actions for s in a.option_strings}
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {name: glob | {s for a in p._actions for s in a.option_strings} for name, p in sub.choices.items()}


_COMMAND = re.compile(r"\bsulcasym((?:\s+-v)?)\s+([a-z][a-z-]*)([^`\n]*)")
_SPAN = re.compile(r"```[a-z]*\n(.*?)```|`([^`\n]+)`", flags=re.S)


def _quoted_commands(text: str):
    """``(command, options)`` of every ``sulcasym CMD ...`` in a code span or block."""
    for m in _SPAN.finditer(text):
        code = m.group(1) if m.group(1) is not None else m.group(2)
        for c in _COMMAND.finditer(code):
            yield c.group(2), re.findall(r"(?<![\w-])--?[A-Za-z][\w-]*", c.group(1) + c.group(3))


DOCS = sorted([README, *(ROOT / "docs").glob("*.md")])


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_quoted_commands_exist(path):
    # reason: a documented option that the parser does not have is a broken instruction (the
    # pages are read without running them); the parser itself is the reference
    commands = _subcommands()
    bad = []
    for name, options in _quoted_commands(path.read_text()):
        if name not in commands:
            bad.append(f"sulcasym {name}")
            continue
        bad += [f"sulcasym {name} {o}" for o in options if o not in commands[name]]
    assert not bad, sorted(set(bad))
