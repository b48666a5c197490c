"""Stiffness, deformation and leg forces of an arm checked with an OpenSees frame model.

The finite-element model is built from the joint centres alone (:mod:`shrm.verify.geometry`)
and each module type's beams (:meth:`~shrm.modules.base.ModuleType.leg_beams`, from the
module's material); it shares no statics with shrm.

Model (3-D, 6 dofs per node, SI units, global axes = m_10)
    Nodes: O_1 and the base joints of module 1 (fixed: the ground), and per module o_i and
    its legs' platform joints; the base joints of module i+1 sit on platform i (O_(i+1) = o_i
    is the same node).  A joint at the centre of its frame (a PS leg's) is that centre's node.
    Rigid bodies: ``rigidLink beam`` from o_i to each platform joint and to each base joint of
    module i+1 (platform i and the twisted base of module i+1 are one body).  Handler
    ``Transformation`` (exact).
    Legs: one ``elasticBeamColumn`` each (Euler-Bernoulli, linear geometric transformation,
    the leg's E, A, Iy = Iz = I), from its base joint node to its platform joint node, the
    joints (the layout's letters, base first) being end releases of the element:
      - U or S: both bending moments released at that end;
      - R: the moment about the beam's local z, which is the R axis, released at that end;
      - P at an end (a passive PS leg's): bending clamped there, the axial force free (A = 0).
    The local z of a beam without an axis is any normal to the leg (Iy = Iz).
    Torsion: every leg ends in an S joint, which releases the moment about the leg axis, so no
    leg carries torsion; the legs join body nodes (they have no spin dof of their own), so
    this release is the element's zero torsional stiffness (J = 0).  G and the config's J
    therefore enter nowhere, whatever their values.
    (Why no separate tip nodes joined by ``equalDOF``: in OpenSeesPy 3.7 a partial equalDOF
    aborts the process under the Lagrange handler, and the Transformation handler silently
    drops an equalDOF whose retained node is itself constrained by a rigidLink.)

Load cases: the six unit wrenches at o_n give the compliance C_FE (columns are the
displacement [u; theta] of o_n, m_10) and K_FE = C_FE^-1; the config's wrench gives the
deformation and every actuated leg's axial force (tension positive) and the constraint
forces (each beam's shear force at its platform joint along the directions of its
``springs``), each the force the platform exerts on the leg, with the signs of
:mod:`shrm.conventions`.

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
from .leg_rows import active, rows_json, split_forces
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
    leg_forces_fe : (n, dof)                  axial forces of the actuated legs (N, tension positive)
    constraint_forces_fe : (n, 6 - dof)       the constraint springs' forces (N), in spring order
    leg_force_error_rel : float               max |dF| / max |F| over all active legs
    constraint_force_error_rel : float or None   the same for the constraint forces (None: the type has none)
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
            "leg_forces_fe": rows_json(self.leg_forces_fe),
            "constraint_forces_fe": rows_json(self.constraint_forces_fe),
            "stiffness_fe": self.stiffness_fe.tolist(),
            "n_nodes": self.n_nodes,
            "n_elements": self.n_elements,
            "notes": list(self.notes),
        }


def _max_rel(a, b):
    """max |a - b| / max |b|; max |a - b| when b = 0; None when there is nothing to compare (a
    type without constraint wrenches has no constraint forces: no check)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    keep = ~np.isnan(b)  # the padding of an arm mixing dofs (NaN in both)
    a, b = a[keep], b[keep]
    if b.size == 0:
        return None
    nb = np.max(np.abs(b))
    d = np.max(np.abs(a - b))
    return float(d / nb) if nb > 0 else float(d)


def _norm_ratio(d, b):
    """|d| / |b| (2-norm, or Frobenius); where a norm overflows or underflows (values near the
    edges of the double range: a load of 1e300 N gave inf / inf = NaN), of the arrays scaled by
    their largest entry first (the plain ratio elsewhere, so ordinary figures keep their bits)."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        nd, nb = np.linalg.norm(d), np.linalg.norm(b)
        r = float(nd / nb)
    s = max(float(np.max(np.abs(d), initial=0.0)), float(np.max(np.abs(b), initial=0.0)))
    if np.isfinite(r) and nb > 0 and (nd > 0 or s == 0) or not 0 < s < np.inf:
        return r
    return float(np.linalg.norm(d / s) / np.linalg.norm(b / s))


def _norm_rel(a, b):
    """|a - b| / |b| (2-norm); |a - b| when b = 0."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if not np.linalg.norm(b) > 0 and not np.any(b):
        return float(np.linalg.norm(a - b))
    return _norm_ratio(a - b, b)


def _fro_rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return _norm_ratio(a - b, b)


def _perpendicular(d):
    """A unit vector normal to d (for a geometric transformation whose orientation is moot)."""
    e = np.eye(3)[int(np.argmin(np.abs(d)))]
    v = np.cross(d, e)
    return v / np.linalg.norm(v)


@dataclass(frozen=True)
class _FEModel:
    end_node: int
    legs: tuple            # per module, the element tags of its actuated legs (leg_names order)
    springs: tuple         # per module, (element tag, direction (3,) in m_10) of each constraint spring
    n_nodes: int
    n_elements: int


#: end release codes of OpenSees' elasticBeamColumn: I end (base), J end (platform)
_AT = (1, 2)


def _releases(joints):
    """The "-releasez", "-releasey" codes of a leg with the joint letters ``joints`` (base
    first): U and S release both bending moments at their end, R the moment about local z."""
    z = y = 0
    for end, letter in zip(_AT, (joints[0], joints[-1])):
        if letter in "US":
            z, y = z + end, y + end
        elif letter == "R":
            z += end
    return [*(["-releasez", z] if z else []), *(["-releasey", y] if y else [])]


class _Counter:
    """Sequential tags of OpenSees' nodes, elements and transformations."""

    def __init__(self):
        self.tags = {"node": 0, "ele": 0, "transf": 0}

    def new(self, kind):
        self.tags[kind] += 1
        return self.tags[kind]


def _joint_nodes(ops, c, centre, points, local, fixed):
    """A node per joint point (m_10) tied to the body node ``centre`` by a rigid link (fixed
    to the ground when ``fixed``); a joint at the frame's origin (``local`` all zero, m_i0 or
    m_i1) is the body node itself."""
    tags = []
    for p, q in zip(points, local):
        if not np.any(q):
            tags.append(centre)
            continue
        t = c.new("node")
        ops.node(t, *map(float, p))
        if fixed:
            ops.fix(t, 1, 1, 1, 1, 1, 1)
        else:
            ops.rigidLink("beam", centre, t)
        tags.append(t)
    return tags


def _leg_element(ops, c, transformation, ends, d, beam, rel, R0):
    """One leg's elasticBeamColumn (a LegBeam with the end releases ``rel``) between the nodes
    ``ends`` along d (m_10); R0 is R(m_10 <- m_i0).  Returns its element tag."""
    t = c.new("transf")
    vz = _perpendicular(d) if beam.z_axis is None else R0 @ np.asarray(beam.z_axis, float)
    ops.geomTransf(transformation, t, *map(float, vz))
    e = c.new("ele")
    ops.element("elasticBeamColumn", e, *ends, beam.A, beam.E, beam.G, 0.0, beam.I, beam.I, t, *rel)
    return e


def build_model(ops, geom, beams, transformation="Linear"):
    """Create the frame model in OpenSees' global domain (after ``wipe``).

    geom : ArmJoints; beams : per module, its type's ``leg_beams`` (a LegBeam per layout leg).
    transformation : "Linear" (the model compared with shrm) or "PDelta" (adds the legs'
    geometric stiffness under their axial forces, which the linear spring model omits).
    """
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    c = _Counter()
    base_master = c.new("node")
    ops.node(base_master, *map(float, geom.base_centers[0]))
    ops.fix(base_master, 1, 1, 1, 1, 1, 1)
    legs, springs = [], []
    for k in range(geom.n):
        layout, R0 = geom.layouts[k], geom.base2world[k, :3, :3]
        a_nodes = _joint_nodes(ops, c, base_master, geom.base_joints[k], [g.base for g in layout], k == 0)
        plat = c.new("node")
        ops.node(plat, *map(float, geom.platform_centers[k]))
        b_nodes = _joint_nodes(ops, c, plat, geom.platform_joints[k], [g.platform for g in layout], False)
        active, cons = [], []
        for j, (leg, beam) in enumerate(zip(layout, beams[k])):
            e = _leg_element(ops, c, transformation, (a_nodes[j], b_nodes[j]),
                             geom.platform_joints[k][j] - geom.base_joints[k][j], beam, _releases(leg.joints), R0)
            if leg.actuated:
                active.append(e)
            cons += [(s, e, R0 @ np.asarray(u, float)) for s, u in beam.springs]
        legs.append(tuple(active))
        springs.append(tuple((e, u) for _, e, u in sorted(cons, key=lambda x: x[0])))
        base_master = plat
    return _FEModel(end_node=base_master, legs=tuple(legs), springs=tuple(springs), n_nodes=c.tags["node"],
                    n_elements=c.tags["ele"])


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
    arm = sol.arm
    geom = independent_arm_geometry(arm, sol.poses)
    try:
        beams = [m.leg_beams(mat) for m, mat in zip(arm.modules, arm.materials)]
    except NotImplementedError as e:
        raise ShrmError(f"OpenSees check: {e} (ModuleType.leg_beams); verify it with --engine mujoco or "
                        "bertini") from None
    log = []
    try:
        fe, C, dev, legs, cons = _run_cases(ops, geom, beams, cfg.wrench, transformation, progress, log, quiet)
    except ShrmError as e:
        raise ShrmError(with_notes(str(e), notes_of(log, "OpenSees"))) from None
    notes = notes_of(log, "OpenSees")
    if any(FAILED.search(t) for t in notes):
        raise ShrmError(with_notes("OpenSees: its solver failed on the frame model (singular?); " + MATERIAL_ADVICE,
                                   notes))
    _require_finite(("the frame model's compliance at o_n", C), ("the frame model's deformation", dev),
                    ("the frame model's leg forces", active(legs, arm.dofs)),
                    ("the frame model's constraint forces", active(cons, [6 - d for d in arm.dofs])))
    C = 0.5 * (C + C.T)
    try:
        K = np.linalg.inv(C)
    except np.linalg.LinAlgError:
        raise ShrmError("OpenSees: the frame model's compliance at o_n is singular; "
                        + MATERIAL_ADVICE) from None
    _require_finite(("the frame model's stiffness at o_n", K))
    K = 0.5 * (K + K.T)
    shrm_legs, shrm_cons = split_forces(arm, st.forces, legs.shape[1], cons.shape[1])
    with np.errstate(all="ignore"):
        errors = dict(stiffness_error_rel=_fro_rel(K, st.stiffness), compliance_error_rel=_fro_rel(C, st.compliance),
                      deformation_error_rel=_norm_rel(dev, st.deformation),
                      leg_force_error_rel=_max_rel(legs, shrm_legs),
                      constraint_force_error_rel=_max_rel(cons, shrm_cons))
    return OpenseesCheck(
        stiffness_fe=K, stiffness_shrm=np.array(st.stiffness), compliance_fe=C,
        compliance_shrm=np.array(st.compliance), deformation_fe=dev, deformation_shrm=np.array(st.deformation),
        leg_forces_fe=legs, constraint_forces_fe=cons, n_nodes=fe.n_nodes, n_elements=fe.n_elements,
        notes=notes, **errors)


#: a line of OpenSees' output that says its results are not to be trusted (it can print "matrix
#: singular" and still report a successful analysis)
FAILED = re.compile(r"singular|fail", re.IGNORECASE)
#: what a non-finite or singular frame model asks for
MATERIAL_ADVICE = "check [material] (and [load]) of the config"


def _require_finite(*named):
    """ShrmError naming the first of the (name, array) pairs that is not finite."""
    for name, value in named:
        a = np.asarray(value, float)
        if not np.all(np.isfinite(a)):
            k = int(np.sum(~np.isfinite(a)))
            raise ShrmError(f"OpenSees check: {name} is not finite ({k} of {a.size} entries inf or nan); "
                            + MATERIAL_ADVICE)


def _run_cases(ops, geom, beams, wrench, transformation, progress, log, quiet):
    """Build the model and run the seven load cases (six unit wrenches, then the config's),
    each inside the capture of OpenSees' output (when ``quiet``), progress outside it.
    Returns (model, C (6, 6), deformation (6,), leg forces (n, dof), constraint forces (n, 6 - dof))."""
    def capture():
        return engine_output(log) if quiet else contextlib.nullcontext()

    nonlinear = transformation != "Linear"
    C = np.zeros((6, 6))
    try:
        with capture():
            fe = build_model(ops, geom, beams, transformation)
        for c in range(6):
            with capture():
                C[:, c] = _solve(ops, fe.end_node, np.eye(6)[c], nonlinear)
                _clear(ops)
            if progress is not None:
                progress(c + 1, 7)
        with capture():
            dev = _solve(ops, fe.end_node, np.array(wrench, float), nonlinear)
            legs, cons = _member_forces(ops, fe)
        if progress is not None:
            progress(7, 7)
    except getattr(ops, "OpenSeesError", ShrmError) as e:
        raise ShrmError(f"OpenSees: {' '.join(str(e).split())}; " + MATERIAL_ADVICE) from None
    finally:
        with capture():
            ops.wipe()
    return fe, C, dev, legs, cons


def _member_forces(ops, fe):
    """Axial forces of the actuated legs (n, dof) and the constraint springs' forces
    (n, 6 - dof) of the solved case: each beam's shear force at its platform end along the
    spring's direction."""
    from ..arm.model import pad_rows

    legs = pad_rows([[ops.basicForce(int(e))[0] for e in row] for row in fe.legs])
    cons = pad_rows([[u @ np.array(ops.eleResponse(int(e), "globalForce")[6:9]) for e, u in row]
                     for row in fe.springs])
    return legs, cons
