"""One thread for the native libraries while the FE solvers run (BLAS, OpenMP, MKL).

Scaling: none (no physics here).

Notes
-----
PARDISO (MKL, Intel OpenMP) and numpy's OpenBLAS each start a team of threads. Used in turn
on a 2-core machine they clash: after a PARDISO call MKL's OpenMP workers keep spinning
(``KMP_BLOCKTIME``) while OpenBLAS wants the second core, and a norm of a 22k vector then takes
7-8 ms instead of 5 us. The FE loops here are sequences of short native calls (assembly,
sparse products, norms, one factorisation), so one thread per library is also the fastest
setting measured (``docs/performance.md``), and it keeps several runs side by side from
oversubscribing the machine. :func:`single_threaded` applies the limit through ``threadpoolctl``
(no environment variables) to the libraries the process has loaded; it is cheap to enter
again (one controller per process, rebuilt by :func:`refresh` when a library is loaded).
"""

from __future__ import annotations

import contextlib
import logging

__all__ = ["refresh", "single_threaded"]

log = logging.getLogger(__name__)

try:  # pragma: no cover - availability depends on the environment
    from threadpoolctl import ThreadpoolController
except Exception:  # noqa: BLE001
    ThreadpoolController = None

_controller = None


def _current():
    """The process's thread-pool controller (built once; :func:`refresh` rebuilds it)."""
    global _controller
    if ThreadpoolController is None:
        return None
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller


def refresh() -> None:
    """Forget the cached controller: call after a native library was loaded (``ctypes``), so
    the next :func:`single_threaded` sees it too."""
    global _controller
    _controller = None


@contextlib.contextmanager
def single_threaded():
    """Context in which BLAS, OpenMP and MKL use one thread each (restored on exit).

    Without ``threadpoolctl`` it does nothing (and says so once in the log).
    """
    ctl = _current()
    if ctl is None:
        if not getattr(single_threaded, "_warned", False):
            log.info("threadpoolctl missing: native thread counts left as they are")
            single_threaded._warned = True
        yield
        return
    with ctl.limit(limits=1):
        yield
