"""The six springs of a 3-RPS module: the legs' axial stiffness and the R joints' constraints.

The model is the paper's RPS leg (Hu et al. 2015, Eq. 34, the RPS row) for all three legs:

- rows 0..2 (``r1..r3``): leg j axial, E S / r_j (N/m), the deflection the Jacobian's leg row
  j measures (r_j' of the twist);
- rows 3..5 (``c1..c3``): the R joint of leg j takes the force along its axis w_j = z x u_j at
  B_j; the leg is then a cantilever of length r_j, clamped in the R joint's plane, bent by a
  tip force normal to that plane: 3 EI / r_j^3 (N/m), the deflection the Jacobian's
  constraint row j measures (B_j's velocity along w_j).

E (Pa), S (m^2), EI (N m^2): the material (shrm.conventions.PAPER_MATERIAL).
"""
import numpy as np


def spring_stiffness(legs, E, S, EI):
    """(..., 6) (N/m) of legs (..., 3) m and the material (broadcasting with ...): unchecked,
    inf or 0 where the products over- or underflow."""
    legs = np.asarray(legs, float)
    E, S, EI = (np.asarray(x, float) for x in (E, S, EI))
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        axial = (E * S)[..., None] / legs
        bend = 3.0 * EI[..., None] / legs**3
    return np.concatenate([axial, bend], -1)
