"""The parameter-space atlas: sweeps of designs, numeric vs analytic domains, figures, recordings."""
