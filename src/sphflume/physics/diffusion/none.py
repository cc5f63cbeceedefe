"""No density diffusion: the null term."""


USES_GRADIENTS = False


def pair(prm, rho_i, rho_j, pr2_i, dx, dz, r2, ir2, fw, vol_j, gi, gj):
    """Zero [kg/m³/s]."""
    return 0.0
