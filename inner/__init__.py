"""inner: nonlinear finite-strain FE of the isolated half-space sulcus; eps_c, a, b."""
