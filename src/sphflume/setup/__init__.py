"""Set-up: the case file (schema, variants, loading), geometry and structures, named faces, mDBC wall surfaces, wavemakers and gates."""
