"""Stiffness, deformation and leg forces of an arm checked with an OpenSees frame model.

The finite-element model is built from the joint centres alone (:mod:`shrm.verify.geometry`)
and the material keys E, S, EI of every module; it shares no statics with shrm.

Model (3-D, 6 dofs per node, SI units, global axes = m_10)
    Nodes: O_1 and A_1j (fixed: the ground), and per module o_i and B_ij; A_(i+1)j sit on
    platform i (O_(i+1) = o_i is the same node).
    Rigid bodies: ``rigidLink beam`` from o_i to B_ij and to A_(i+1)j (platform i and the
    twisted base of module i+1 are one body).  Handler ``Transformation`` (exact).
    Legs: one ``elasticBeamColumn`` each (Euler-Bernoulli, linear geometric transformation,
    E, A = S, Iy = Iz = EI / E), from its base joint node to its platform joint node, the
    joints being end releases of the element:
      - UPS legs (A_i1-B_i1, A_i3-B_i3): U and S release both bending moments at both ends;
      - RPS leg (A_i2-B_i2): the element's local z is X_i (normal to the leg, which lies in
        the Y_i Z_i plane); the R joint releases the moment about X_i at A_i2, the S joint
        both bending moments at B_i2 -- out of its plane the leg is a cantilever;
      - PS leg (O_i-o_i): the P joint at O_i releases the axial force (A = 0), bending is
        clamped there, the S joint at o_i releases both bending moments.
    Torsion: every leg ends in an S joint, which releases the moment about the leg axis, so no
    leg carries torsion; the legs join body nodes (they have no spin dof of their own), so
    this release is the element's zero torsional stiffness (J = 0).  G and the config's J
    therefore enter nowhere, whatever their values.
    (Why no separate tip nodes joined by ``equalDOF``: in OpenSeesPy 3.7 a partial equalDOF
    aborts the process under the Lagrange handler, and the Transformation handler silently
    drops an equalDOF whose retained node is itself constrained by a rigidLink.)

Load cases: the six unit wrenches at o_n give the compliance C_FE (columns are the
displacement [u; theta] of o_n, m_10) and K_FE = C_FE^-1; the config's wrench gives the
deformation and every leg's axial force (tension positive) and the constraint forces
(the PS leg's shear force at its tip along X_i and Y_i, the RPS leg's along X_i), each
the force the platform exerts on the leg, with the signs of :mod:`shrm.conventions`.

OpenSeesPy keeps one global model; every call here starts and ends with ``wipe()``.  What
OpenSees prints is captured (:mod:`._quiet`): it becomes the check's ``notes``, or the end of
the error message when a load case fails.
"""
import contextlib
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..tolerances import OPENSEES_MAX_ITER, OPENSEES_TOL
from ._engines import import_opensees
from ._quiet import engine_output, notes_of, with_notes
from .geometry import independent_arm_geometry


@dataclass(frozen=True)
class OpenseesCheck:
    """OpenSees against shrm for one arm.

    stiffness_fe, stiffness_shrm : (6, 6)     K at o_n in m_10
    compliance_fe, compliance_shrm : (6, 6)   C
    stiffness_error_rel : float               |K_FE - K|_F / |K|_F
    compliance_error_rel : float              |C_FE - C|_F / |C|_F
    deformation_fe, deformation_shrm : (6,)   [dp (m); dtheta (rad)] of o_n under the load
    deformation_error_rel : float             |difference| / |shrm|
    leg_forces_fe : (n, 3)                    axial forces of legs 1..3 (N, tension positive)
    constraint_forces_fe : (n, 3)             [F_p1, F_p2, F_p3] (N)
    leg_force_error_rel : float               max |dF| / max |F| over all active legs
    constraint_force_error_rel : float        the same for the constraint forces
    n_nodes, n_elements : int
    notes : tuple of str                      what OpenSees printed during the check, "OpenSees: ..."
    """

    stiffness_fe: np.ndarray
    stiffness_shrm: np.ndarray
    compliance_fe: np.ndarray
    compliance_shrm: np.ndarray
    stiffness_error_rel: float
    compliance_error_rel: float
    deformation_fe: np.ndarray
    deformation_shrm: np.ndarray
    deformation_error_rel: float
    leg_forces_fe: np.ndarray
    constraint_forces_fe: np.ndarray
    leg_force_error_rel: float
    constraint_force_error_rel: float
    n_nodes: int
    n_elements: int
    notes: tuple = ()

    def to_json(self):
        """Plain-Python dict (the ``opensees`` section of ``shrm verify --json``)."""
        return {
            "stiffness_error_rel": self.stiffness_error_rel,
            "compliance_error_rel": self.compliance_error_rel,
            "deformation_error_rel": self.deformation_error_rel,
            "leg_force_error_rel": self.leg_force_error_rel,
            "constraint_force_error_rel": self.constraint_force_error_rel,
            "deformation_fe": self.deformation_fe.tolist(),
            "deformation_shrm": self.deformation_shrm.tolist(),
            "leg_forces_fe": self.leg_forces_fe.tolist(),
            "constraint_forces_fe": self.constraint_forces_fe.tolist(),
            "stiffness_fe": self.stiffness_fe.tolist(),
            "n_nodes": self.n_nodes,
            "n_elements": self.n_elements,
            "notes": list(self.notes),
        }


def _max_rel(a, b):
    """max |a - b| / max |b|; max |a - b| when b = 0."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    nb = np.max(np.abs(b))
    d = np.max(np.abs(a - b))
    return float(d / nb) if nb > 0 else float(d)


def _norm_rel(a, b):
    """|a - b| / |b| (2-norm); |a - b| when b = 0."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    nb = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / nb) if nb > 0 else float(np.linalg.norm(a - b))


def _fro_rel(a, b):
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def _perpendicular(d):
    """A unit vector normal to d (for a geometric transformation whose orientation is moot)."""
    e = np.eye(3)[int(np.argmin(np.abs(d)))]
    v = np.cross(d, e)
    return v / np.linalg.norm(v)


@dataclass(frozen=True)
class _FEModel:
    end_node: int
    legs: np.ndarray       # (n, 3) element tags of the active legs
    ps: np.ndarray         # (n,) element tags of the PS legs
    X: np.ndarray          # (n, 3) X_i in m_10
    Y: np.ndarray          # (n, 3) Y_i in m_10
    n_nodes: int
    n_elements: int


def build_model(ops, geom, materials, transformation="Linear"):
    """Create the frame model in OpenSees' global domain (after ``wipe``).

    geom : ArmGeometry; materials : sequence of n dicts with E, S, EI (G is passed to the
    elements; no leg carries torsion, see the module docstring).
    transformation : "Linear" (the model compared with shrm) or "PDelta" (adds the legs'
    geometric stiffness under their axial forces, which the linear spring model omits).
    """
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    n = geom.n
    counter = {"node": 0, "ele": 0, "transf": 0}

    def new(kind):
        counter[kind] += 1
        return counter[kind]

    def node(p):
        t = new("node")
        ops.node(t, *map(float, p))
        return t

    legs, ps = np.zeros((n, 3), int), np.zeros(n, int)
    base_master = node(geom.base_centers[0])
    ops.fix(base_master, 1, 1, 1, 1, 1, 1)
    for k in range(n):
        mat = materials[k]
        E, S, I, G = mat["E"], mat["S"], mat["EI"] / mat["E"], mat["G"]
        X = geom.base2world[k, :3, 0]
        A_nodes = [node(p) for p in geom.base_joints[k]]
        for a in A_nodes:
            if k == 0:
                ops.fix(a, 1, 1, 1, 1, 1, 1)
            else:
                ops.rigidLink("beam", base_master, a)
        plat = node(geom.platform_centers[k])
        B_nodes = [node(p) for p in geom.platform_joints[k]]
        for b in B_nodes:
            ops.rigidLink("beam", plat, b)
        for j in range(3):
            d = geom.platform_joints[k, j] - geom.base_joints[k, j]
            t = new("transf")
            if j == 1:
                # RPS: local z = X_i; R joint releases Mz at A_i2, S releases My and Mz at B_i2
                ops.geomTransf(transformation, t, *map(float, X))
                rel = ["-releasez", 3, "-releasey", 2]
            else:
                # UPS: U and S release both bending moments at both ends
                ops.geomTransf(transformation, t, *map(float, _perpendicular(d)))
                rel = ["-releasez", 3, "-releasey", 3]
            legs[k, j] = e = new("ele")
            ops.element("elasticBeamColumn", e, A_nodes[j], B_nodes[j], S, E, G, 0.0, I, I, t, *rel)
        # PS leg: P joint (A = 0) clamped at O_i, S joint at o_i releases My and Mz
        t = new("transf")
        ops.geomTransf(transformation, t, *map(float, X))
        ps[k] = e = new("ele")
        ops.element("elasticBeamColumn", e, base_master, plat, 0.0, E, G, 0.0, I, I, t,
                    "-releasez", 2, "-releasey", 2)
        base_master = plat
    return _FEModel(end_node=base_master, legs=legs, ps=ps, X=geom.base2world[:, :3, 0],
                    Y=geom.base2world[:, :3, 1], n_nodes=counter["node"], n_elements=counter["ele"])


def _solve(ops, node, wrench, nonlinear=False, tol=OPENSEES_TOL, max_iter=OPENSEES_MAX_ITER):
    """One static load case: ``wrench`` (6,) at ``node``; returns nodeDisp (6,).

    Linear: one step of the Linear algorithm.  nonlinear: Newton to a displacement increment
    of ``tol`` (m or rad) within ``max_iter`` iterations (for the PDelta transformation).
    """
    ops.reset()
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(node, *map(float, wrench))
    ops.constraints("Transformation")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    if nonlinear:
        ops.test("NormDispIncr", tol, max_iter)
        ops.algorithm("Newton")
    else:
        ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise ShrmError("OpenSees: static analysis failed (singular frame model?); " + MATERIAL_ADVICE)
    u = np.array(ops.nodeDisp(node), float)
    return u


def _clear(ops):
    ops.wipeAnalysis()
    ops.remove("loadPattern", 1)
    ops.remove("timeSeries", 1)


def check_opensees(sol, *, transformation="Linear", progress=None, quiet=True):
    """Build the FE model of ``sol``'s arm and compare K, C W and the leg forces with shrm.

    Parameters
    ----------
    sol : ArmSolution
    transformation : str   "Linear" (default; small displacements, as shrm's model) or "PDelta"
                           (geometric stiffness of the legs under load, solved by Newton): a
                           by-design difference, for :mod:`docs/verification.md`
    progress : callable(done, total) or None   called after each of the 7 load cases
    quiet : bool   capture what OpenSees prints (descriptors 1 and 2, :mod:`._quiet`) into the
                   check's ``notes``, or into the error message when the analysis fails;
                   False lets it through.  Either way its "Process 0 Terminating" at
                   interpreter exit is muted (:func:`~._quiet.mute_exit_banner`).

    Returns
    -------
    OpenseesCheck

    Raises
    ------
    ShrmError   a load case fails, or a result of the frame model is not finite
    """
    if transformation not in ("Linear", "PDelta"):
        raise ShrmError(f"opensees: transformation must be 'Linear' or 'PDelta', got {transformation!r}")
    ops = import_opensees()
    cfg, st = sol.config, sol.statics
    _require_finite(("shrm's stiffness K", st.stiffness), ("shrm's compliance C", st.compliance),
                    ("shrm's deformation C W", st.deformation), ("shrm's spring forces", st.forces))
    geom = independent_arm_geometry(sol.L, sol.l, sol.poses, np.deg2rad(cfg.twist_deg))
    log = []
    try:
        fe, C, dev, legs, cons = _run_cases(ops, geom, cfg, transformation, progress, log, quiet)
    except ShrmError as e:
        raise ShrmError(with_notes(str(e), notes_of(log, "OpenSees"))) from None
    notes = notes_of(log, "OpenSees")
    if any(FAILED.search(t) for t in notes):
        raise ShrmError(with_notes("OpenSees: its solver failed on the frame model (singular?); " + MATERIAL_ADVICE,
                                   notes))
    _require_finite(("the frame model's compliance at o_n", C), ("the frame model's deformation", dev),
                    ("the frame model's leg forces", legs), ("the frame model's constraint forces", cons))
    C = 0.5 * (C + C.T)
    try:
        K = np.linalg.inv(C)
    except np.linalg.LinAlgError:
        raise ShrmError("OpenSees: the frame model's compliance at o_n is singular; "
                        + MATERIAL_ADVICE) from None
    _require_finite(("the frame model's stiffness at o_n", K))
    K = 0.5 * (K + K.T)
    with np.errstate(all="ignore"):
        errors = dict(stiffness_error_rel=_fro_rel(K, st.stiffness), compliance_error_rel=_fro_rel(C, st.compliance),
                      deformation_error_rel=_norm_rel(dev, st.deformation),
                      leg_force_error_rel=_max_rel(legs, st.forces[:, :3]),
                      constraint_force_error_rel=_max_rel(cons, st.forces[:, 3:]))
    return OpenseesCheck(
        stiffness_fe=K, stiffness_shrm=np.array(st.stiffness), compliance_fe=C,
        compliance_shrm=np.array(st.compliance), deformation_fe=dev, deformation_shrm=np.array(st.deformation),
        leg_forces_fe=legs, constraint_forces_fe=cons, n_nodes=fe.n_nodes, n_elements=fe.n_elements,
        notes=notes, **errors)


#: a line of OpenSees' output that says its results are not to be trusted (it can print "matrix
#: singular" and still report a successful analysis)
FAILED = re.compile(r"singular|fail", re.IGNORECASE)
#: what a non-finite or singular frame model asks for
MATERIAL_ADVICE = "check [material] E, S and EI (and [load]) of the config"


def _require_finite(*named):
    """ShrmError naming the first of the (name, array) pairs that is not finite."""
    for name, value in named:
        a = np.asarray(value, float)
        if not np.all(np.isfinite(a)):
            k = int(np.sum(~np.isfinite(a)))
            raise ShrmError(f"OpenSees check: {name} is not finite ({k} of {a.size} entries inf or nan); "
                            + MATERIAL_ADVICE)


def _run_cases(ops, geom, cfg, transformation, progress, log, quiet):
    """Build the model and run the seven load cases (six unit wrenches, then the config's),
    each inside the capture of OpenSees' output (when ``quiet``), progress outside it.
    Returns (model, C (6, 6), deformation (6,), leg forces (n, 3), constraint forces (n, 3))."""
    def capture():
        return engine_output(log) if quiet else contextlib.nullcontext()

    nonlinear = transformation != "Linear"
    C = np.zeros((6, 6))
    try:
        with capture():
            fe = build_model(ops, geom, [mc.material for mc in cfg.modules], transformation)
        for c in range(6):
            with capture():
                C[:, c] = _solve(ops, fe.end_node, np.eye(6)[c], nonlinear)
                _clear(ops)
            if progress is not None:
                progress(c + 1, 7)
        with capture():
            dev = _solve(ops, fe.end_node, np.array(cfg.wrench, float), nonlinear)
            legs, cons = _member_forces(ops, fe, geom.n)
        if progress is not None:
            progress(7, 7)
    except getattr(ops, "OpenSeesError", ShrmError) as e:
        raise ShrmError(f"OpenSees: {' '.join(str(e).split())}; " + MATERIAL_ADVICE) from None
    finally:
        with capture():
            ops.wipe()
    return fe, C, dev, legs, cons


def _member_forces(ops, fe, n):
    """Axial forces of the active legs (n, 3) and the constraint forces (n, 3) of the solved case."""
    legs = np.array([[ops.basicForce(int(e))[0] for e in row] for row in fe.legs])
    cons = np.zeros((n, 3))
    for k in range(n):
        f_ps = np.array(ops.eleResponse(int(fe.ps[k]), "globalForce")[6:9])
        f_rps = np.array(ops.eleResponse(int(fe.legs[k, 1]), "globalForce")[6:9])
        cons[k] = [fe.X[k] @ f_ps, fe.Y[k] @ f_ps, fe.X[k] @ f_rps]
    return legs, cons
