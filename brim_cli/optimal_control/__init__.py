"""Optimal control by direct collocation (see `brim_cli.optimal_control.problem`)."""
