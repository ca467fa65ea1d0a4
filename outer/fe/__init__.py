"""Finite-element plumbing shared by the linear (outer) and nonlinear (inner) solvers."""
