"""Checks and reports: model checking of the nets, Drake checks of the arm model, benchmarks."""
