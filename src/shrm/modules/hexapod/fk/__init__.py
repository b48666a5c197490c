"""All-solutions forward kinematics of the 6-UPS (Gough-Stewart) module (docs/hexapod-fk.md).

:func:`fk_all` (base (..., 6, 3) m in m_i0, platform (..., 6, 3) m in m_i1, legs (..., 6) m)
returns a :class:`HexapodFkAll`: the 40 complex solutions and the polished real ones.
The compiled kernel (numba) is imported when first needed.
"""
from .result import AT_INFINITY, FAILED, MISSING, N_SOLUTIONS, REGULAR, SINGULAR, STATUS_NAMES, HexapodFkAll
from .solve import fk_all

__all__ = ["fk_all", "HexapodFkAll", "N_SOLUTIONS", "REGULAR", "AT_INFINITY", "SINGULAR", "FAILED", "MISSING",
           "STATUS_NAMES"]
