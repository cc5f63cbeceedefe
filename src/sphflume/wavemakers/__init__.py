"""Wavemaker board motions, one law per module (thesis §5.3; Goring 1978)."""
