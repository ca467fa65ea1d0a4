"""Figures: the theory's curves, the phase diagram of a film, a simulation's branch and cells,
and a sweep against the theory. Figures are built as :class:`matplotlib.figure.Figure` objects,
without pyplot, so that the caller's backend is never switched.

Modules: :mod:`~sulcasym.plotting.theory`, :mod:`~sulcasym.plotting.phase`,
:mod:`~sulcasym.plotting.simulation`, :mod:`~sulcasym.plotting.sweep`.
"""
