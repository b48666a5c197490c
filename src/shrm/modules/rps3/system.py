"""The 3-RPS forward kinematics as a polynomial system for a homotopy solver (Bertini)."""
import numpy as np

from ...errors import ShrmError
from .tolerances import RPS3_SYSTEM_IMAG_TOL
from . import geometry

#: which real solutions ``to_pose`` calls real: the upright family's (the pose chart of l), the
#: twisted family's (the chart of -l; derivation/rps3.md), or any (each posed in its own chart)
FAMILIES = ("upright", "twisted", "any")


def polynomial_system(L, l, legs, family="upright"):
    """(variables, equations, to_pose) of one module (m): the sides E_jk (:mod:`.polynomial`) in
    c_j, s_j = cos, sin theta_j and c_j^2 + s_j^2 = 1 (l enters them as l^2 only: both families
    solve them).  to_pose(solution) gives (pose (3,), real): real is False for a complex
    solution or a mode outside ``family`` (:data:`FAMILIES`): "upright", the default, the type's
    poses; "twisted", the modes :func:`.fk_all.fk_all` reports as ``twisted``, posed in the
    chart of l -> -l as its ``twisted_poses``; "any", both (all its real modes, ``count``)."""
    if family not in FAMILIES:
        raise ShrmError(f"3-RPS polynomial_system: family must be one of {FAMILIES}, got {family!r}")
    names = ("c1", "s1", "c2", "s2", "c3", "s3")
    r = [repr(float(x)) for x in legs]
    Lr, lr = repr(float(L)), repr(float(l))
    eqs = []
    for j, k in ((0, 1), (1, 2), (2, 0)):
        cj, sj, ck, sk = names[2 * j], names[2 * j + 1], names[2 * k], names[2 * k + 1]
        eqs.append(f"3*{Lr}^2 + {r[j]}^2 + {r[k]}^2 - 3*{lr}^2 + 3*{Lr}*{r[j]}*{cj} + 3*{Lr}*{r[k]}*{ck}"
                   f" + {r[j]}*{r[k]}*{cj}*{ck} - 2*{r[j]}*{r[k]}*{sj}*{sk}")
    eqs += [f"{names[2 * j]}^2 + {names[2 * j + 1]}^2 - 1" for j in range(3)]
    wanted = {"upright": (False,), "twisted": (True,), "any": (False, True)}[family]

    def to_pose(sol):
        sol = np.asarray(sol, complex)
        real = bool(np.all(np.abs(sol.imag) <= RPS3_SYSTEM_IMAG_TOL * np.maximum(1.0, np.abs(sol))))
        theta = np.arctan2(sol.real[1::2], sol.real[0::2])
        P = geometry.joints_from_angles(L, np.asarray(legs, float), theta)
        twisted = 3 * L + float(np.sum(legs * np.cos(theta))) < 0
        return geometry.pose_from_joints(P, -l if twisted else l), real and twisted in wanted

    return names, eqs, to_pose
