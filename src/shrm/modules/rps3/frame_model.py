"""The legs of a 3-RPS module as the beams of a frame model (the springs of :mod:`.springs`).

Every leg is an Euler-Bernoulli beam of Young's modulus E, cross-section S (axial spring
E S / r_j) and second moment EI / E about both section axes.  Its section's local z is its
R axis w_j = z x u_j (m_i0, :mod:`.geometry`): the R joint releases the bending moment about
w_j at A_j (the leg turns freely in its plane), the S joint both at B_j, so the leg resists a
force normal to its plane, along w_j at B_j, as a cantilever of length r_j clamped at A_j:
3 EI / r_j**3, the constraint spring c_j (row 3 + j).  Frames: :mod:`shrm.conventions`.
"""
from ...conventions import PAPER_MATERIAL as MATERIAL_DEFAULT
from ..base import LegBeam
from . import geometry


def leg_beams(material):
    """(LegBeam of r1, r2, r3) for a material {E, S, EI[, G]} (Pa, m^2, N m^2, Pa); G enters
    no stiffness (the S joints release every leg's torsion), the default's when absent."""
    E, S, EI = (float(material[k]) for k in ("E", "S", "EI"))
    G = float(material.get("G", MATERIAL_DEFAULT["G"]))
    I = EI / E
    return tuple(LegBeam(E, S, I, G, geometry.W[j].copy(), ((3 + j, geometry.W[j].copy()),)) for j in range(3))
