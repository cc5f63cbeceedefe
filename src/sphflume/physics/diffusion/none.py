"""No density diffusion: the null term."""


def pair(prm, rho_i, rho_j, pr2_i, dz, r2, ir2, fw, vol_j):
    """Zero [kg/m³/s]."""
    return 0.0
