"""Measurements taken during a run (gauges, pressure probes, forces, velocity profiles, overtopping, board trajectories, frames), each built from the case through one table (``TABLE``)."""
