"""Old name of :mod:`inner.sulcus.inner_constants`, kept only for :mod:`inner.cache` (whose
import is changed where the cache gets its one owner); import from ``inner.sulcus``."""

from .sulcus.inner_constants import FULL, QUICK, ComputeSettings, compute_inner_constants  # noqa: F401
