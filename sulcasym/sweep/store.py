"""The content-addressed store of a sweep: one JSON file per task, keyed by what produced it.

Scaling: as :mod:`sulcasym.fe.comparison`.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import asdict
from pathlib import Path

from inner.slab.simulation import SimulationSpec

from .. import __version__
from ..serialize import json_safe
from ..constants import InnerConstants

__all__ = ["task_key", "task_name", "ResultStore", "DEFAULT_TASK_NAME", "json_default"]


#: The name hashed for the default task, :func:`sulcasym.sweep.simulate_task`: pinned, so that a
#: store written before its module moved is still found (``tests/sweep/test_store_key.py``).
DEFAULT_TASK_NAME = "sulcasym.sweep.simulate_task"


def task_name(task) -> str:
    """The name hashed for ``task``: its ``task_name`` attribute if it has one (the default
    task's is :data:`DEFAULT_TASK_NAME`), else its module and qualified name."""
    if task is None:
        return DEFAULT_TASK_NAME
    return getattr(task, "task_name", None) or f"{task.__module__}.{task.__qualname__}"


#: Fields added to :class:`inner.slab.simulation.SimulationSpec` after stores were written, with
#: the value that means what a spec without them meant: at that value they are left out of the
#: hashed spec, so the stores written before them keep their keys.
LATER_FIELDS = {"loading": "compression", "depth_strain": None}


def task_key(spec: SimulationSpec, constants: InnerConstants, task=None) -> str:
    """The content address (sha256 hex) of a task: its full spec (the :data:`LATER_FIELDS` at
    their old meaning left out), the package version, the inner constants' values and the task
    function's name."""
    fields = {k: v for k, v in asdict(spec).items() if not (k in LATER_FIELDS and v == LATER_FIELDS[k])}
    payload = {"spec": fields, "version": __version__, "task": task_name(task),
               "constants": {"eps_c": repr(constants.eps_c), "a": repr(constants.a), "b": repr(constants.b)}}
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=repr).encode()).hexdigest()


def json_default(value):
    """JSON for numpy scalars and arrays."""
    return value.tolist() if hasattr(value, "tolist") else repr(value)


class ResultStore:
    """A directory of task results, one JSON file per content address (``<key>.json``),
    each written atomically, so a reader never sees a half-written result."""

    def __init__(self, root):
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.root / f"{key}.json"

    def get(self, key: str) -> dict | None:
        p = self.path(key)
        return json.loads(p.read_text()) if p.is_file() else None

    def put(self, key: str, entry: dict) -> Path:
        fd, tmp = tempfile.mkstemp(dir=self.root, prefix=f".{key[:12]}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as f:
                json.dump(json_safe(entry), f, indent=1, default=json_default)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path(key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return self.path(key)
