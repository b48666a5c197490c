"""The spanning tree of an exported MJCF model (:func:`.mjcf.arm_mjcf`) built through
Pinocchio's Python API (``Model.addJoint``, ``appendBodyToJoint``, ``addBodyFrame``), not its
MJCF parser: the parser's time and memory grow steeply with the depth of the body tree (about
8 s and 0.9 GB at 20 modules, more than 20 GB at 100), this walk is linear.

The same model as ``pin.buildModelFromMJCF`` (:mod:`.pinocchio_dynamics`) for the elements the
exporter writes: body ``pos`` / ``quat`` (w, x, y, z) in the parent's frame; joints ``hinge``
(RX / RY / RZ along a unit axis, else RevoluteUnaligned), ``slide`` (PX / PY / PZ, else
PrismaticUnaligned), ``ball`` (Spherical), each at its ``pos`` in its body; several joints in one
body (a U joint) as one composite joint ``Composite_<first joint>`` of them in turn, as the
parser names it; ``<inertial>`` (pos, mass, diaginertia rotated by quat, or fullinertia
xx yy zz xy xz yz) in the body's frame; a body without a joint welded to its parent's joint
(with a frame ``<body>_fixed`` unless on the world); ``site`` as an operational frame; gravity
from ``<option gravity>``.  Joints and frames follow the document (depth first), as the
parser's do, so q and v coordinates, names and frames agree (tests/test_pinocchio_tree.py).
"""
import xml.etree.ElementTree as ET

import numpy as np

from ..errors import ShrmError


def _vec(el, key, default):
    text = el.get(key)
    return np.array(default if text is None else [float(x) for x in text.split()], float)


def _quat_matrix(q):
    """Rotation matrix (3, 3) of the quaternion (w, x, y, z) (normalised, as MuJoCo does)."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _placement(pin, el):
    """The SE3 of an element's pos / quat in its parent's frame."""
    return pin.SE3(_quat_matrix(_vec(el, "quat", [1, 0, 0, 0])), _vec(el, "pos", [0, 0, 0]))


def _joint_model(pin, joint):
    """The Pinocchio joint model of one MJCF ``<joint>`` (hinge, slide or ball)."""
    kind = joint.get("type", "hinge")
    if kind == "ball":
        return pin.JointModelSpherical()
    axis = _vec(joint, "axis", [0, 0, 1])
    axis = axis / np.linalg.norm(axis)
    aligned = [k for k in range(3) if axis[k] == 1.0]
    if kind == "hinge":
        return (pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ)[aligned[0]]() if aligned else \
            pin.JointModelRevoluteUnaligned(axis)
    if kind == "slide":
        return (pin.JointModelPX, pin.JointModelPY, pin.JointModelPZ)[aligned[0]]() if aligned else \
            pin.JointModelPrismaticUnaligned(axis)
    raise ShrmError(f"Pinocchio tree: joint {joint.get('name')!r}: no model of type {kind!r} (hinge, slide or ball)")


def _body_joint(pin, joints):
    """(joint model, name, its anchor in the body's frame) of a body's joints: one joint as it
    is, several as a composite of them in turn (each after the previous one's anchor)."""
    anchors = [_vec(j, "pos", [0, 0, 0]) for j in joints]
    if len(joints) == 1:
        return _joint_model(pin, joints[0]), joints[0].get("name"), anchors[0]
    comp = pin.JointModelComposite()
    for k, j in enumerate(joints):
        offset = anchors[k] - (anchors[k - 1] if k else anchors[k])
        comp.addJoint(_joint_model(pin, j), pin.SE3(np.eye(3), offset))
    return comp, "Composite_" + joints[0].get("name"), anchors[-1]


def _inertia(pin, el):
    """The body's ``<inertial>`` as a pin.Inertia in the body's frame (zero if none)."""
    if el is None:
        return pin.Inertia.Zero()
    if el.get("fullinertia") is not None:
        xx, yy, zz, xy, xz, yz = _vec(el, "fullinertia", None)
        I = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    else:
        R = _quat_matrix(_vec(el, "quat", [1, 0, 0, 0]))
        I = R @ np.diag(_vec(el, "diaginertia", None)) @ R.T
    return pin.Inertia(float(el.get("mass")), _vec(el, "pos", [0, 0, 0]), I)


def _add_body(pin, model, body, joint_id, at, frame_id, stop=()):
    """Add ``body`` (and its subtree but the bodies named in ``stop``) whose frame sits at
    ``at`` (SE3) in joint ``joint_id``'s frame before its own joints; ``frame_id`` the parent
    body's frame."""
    joints = body.findall("joint")
    if joints:
        jmodel, name, anchor = _body_joint(pin, joints)
        joint_id = model.addJoint(joint_id, jmodel, at * pin.SE3(np.eye(3), anchor), name)
        frame_id = model.addJointFrame(joint_id, frame_id)
        at = pin.SE3(np.eye(3), -anchor)
    elif frame_id:                                          # welded to a moving parent, as the parser marks it
        frame_id = model.addFrame(pin.Frame(body.get("name") + "_fixed", joint_id, frame_id, at,
                                            pin.FrameType.FIXED_JOINT))
    model.appendBodyToJoint(joint_id, _inertia(pin, body.find("inertial")), at)
    frame_id = model.addBodyFrame(body.get("name"), joint_id, at, frame_id)
    for site in body.findall("site"):
        model.addFrame(pin.Frame(site.get("name"), joint_id, frame_id, at * _placement(pin, site),
                                 pin.FrameType.OP_FRAME))
    for child in body.findall("body"):
        if child.get("name") not in stop:
            _add_body(pin, model, child, joint_id, at * _placement(pin, child), frame_id, stop)
        else:                                               # the cut: a marker of where the subtree hangs
            model.addFrame(pin.Frame(child.get("name"), joint_id, frame_id, at * _placement(pin, child),
                                     pin.FrameType.OP_FRAME))


def build_tree(pin, xml, *, root=None, stop=()):
    """The Pinocchio model (pin.Model) of the MJCF text ``xml``'s body tree, gravity included;
    with ``root`` (a body's name) only its subtree, hung on a free-flyer joint "root" (its
    frame the body's); the subtrees of the bodies named in ``stop`` left out."""
    doc = ET.fromstring(xml)
    model = pin.Model()
    option = doc.find("option")
    if option is not None and option.get("gravity") is not None:
        model.gravity.linear = _vec(option, "gravity", None)
    if root is None:
        for body in doc.find("worldbody").findall("body"):
            if body.get("name") not in stop:
                _add_body(pin, model, body, 0, _placement(pin, body), 0, stop)
        return model
    body = next(b for b in doc.iter("body") if b.get("name") == root)
    if body.find("joint") is not None:
        raise ShrmError(f"Pinocchio tree: root body {root!r} has joints (a welded body wanted)")
    j = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root")
    _add_body(pin, model, body, j, pin.SE3.Identity(), model.addJointFrame(j, 0), stop)
    return model


class SegmentedRnea:
    """Pinocchio's ``rnea`` of a tree too large for one ``pin.Data`` (Pinocchio 3-4's Data
    holds nv x nv x nv tensors of second-order derivatives, about 8 nv^3 doubles: 4 GB at
    nv = 400), cut at welded bodies into a chain of segments, each its own model and data.

    ``cuts`` : names of welded bodies along one chain, root to tip; segment 0 is the tree up
    to the first cut, segment s >= 1 the subtree of cuts[s - 1] up to the next, on a
    free-flyer joint.  :meth:`rnea` (q, v, a of the whole tree, the order of
    ``build_tree(pin, xml)``) is two passes: root to tip, each segment's forwardKinematics
    from its root body's pose, spatial velocity and acceleration (local) in its parent
    segment; tip to root, each segment's rnea with its child's root wrench applied at the
    cut (an external force).  Exact: the same recursion, arranged by segments.
    """

    def __init__(self, pin, xml, cuts):
        self.pin, cuts = pin, list(cuts)
        full = build_tree(pin, xml)                 # only its index maps (a Model is small)
        self.nq, self.nv = full.nq, full.nv
        self.segs = [self._segment(full, build_tree(pin, xml, root=root, stop=cuts), nxt)
                     for root, nxt in zip([None] + cuts, cuts + [None])]

    def _segment(self, full, m, cut):
        """(model, data, q/v index pairs (segment, whole), the cut's frame id, fext)."""
        pin, first = self.pin, 1 if m.names[1] != "root" else 2
        iq, iv = [], []
        for j in range(first, m.njoints):
            js, jf = m.joints[j], full.joints[full.getJointId(m.names[j])]
            iq += zip(range(js.idx_q, js.idx_q + js.nq), range(jf.idx_q, jf.idx_q + jf.nq))
            iv += zip(range(js.idx_v, js.idx_v + js.nv), range(jf.idx_v, jf.idx_v + jf.nv))
        fext = pin.StdVec_Force()
        for _ in range(m.njoints):
            fext.append(pin.Force.Zero())
        return dict(m=m, d=m.createData(), iq=np.array(iq, int).T, iv=np.array(iv, int).T,
                    cut=None if cut is None else m.getFrameId(cut), fext=fext, root=first == 2)

    def _local(self, q, v, a):
        """Each segment's (q, v, a) with its root body's motion (pass 1)."""
        pin, out, motion = self.pin, [], None
        for s in self.segs:
            m, d = s["m"], s["d"]
            qs, vs, as_ = np.zeros(m.nq), np.zeros(m.nv), np.zeros(m.nv)
            qs[s["iq"][0]], vs[s["iv"][0]], as_[s["iv"][0]] = q[s["iq"][1]], v[s["iv"][1]], a[s["iv"][1]]
            if s["root"]:
                qs[:7], vs[:6], as_[:6] = motion
            out.append((qs, vs, as_))
            if s["cut"] is not None:
                pin.forwardKinematics(m, d, qs, vs, as_)
                f, loc = s["cut"], pin.ReferenceFrame.LOCAL
                motion = (pin.SE3ToXYZQUAT(pin.updateFramePlacement(m, d, f)),
                          pin.getFrameVelocity(m, d, f, loc).vector, pin.getFrameAcceleration(m, d, f, loc).vector)
        return out

    def rnea(self, q, v, a):
        """tau (nv,) of the whole tree at (q, v, a): M a + C v + g."""
        pin, tau, child = self.pin, np.zeros(self.nv), None
        for s, (qs, vs, as_) in zip(self.segs[::-1], self._local(q, v, a)[::-1]):
            m = s["m"]
            if child is not None:
                fr = m.frames[s["cut"]]
                s["fext"][fr.parentJoint] = fr.placement.act(-child)
            tau[s["iv"][1]] = pin.rnea(m, s["d"], qs, vs, as_, s["fext"])[s["iv"][0]]
            child = s["d"].f[1] if s["root"] else None
        return tau
