"""The engine: particle storage, neighbour search, compiled loops, the model (state + evaluation), boundary treatments, integrators, stability watch and damping zones."""
