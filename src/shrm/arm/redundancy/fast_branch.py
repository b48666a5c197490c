"""The fast route's working-branch checks (docs/redundancy.md "Speed"): one continuation per solve
where it can, never a result off the working branch.

The working mode at legs r (:mod:`shrm.arm.branch`) is the end of the continuation from the home
pose along the straight leg segment to r: a function of r alone, not of the path the iteration
took.  The fast loop's test on the leg Jacobian determinants (no sign change, none near zero)
keeps the iterates in one aspect, but that is no proof that they stay in the working mode (two
modes may share an aspect, and the straight path to the new legs may meet a singularity the
iterates never saw), so the result is always checked.  What is saved is the check of the start:
the plain solve is first made without it (``branch="tracked"``, the same compiled solve, so the
same bits), and checked (``branch="working"``, with arm_ik's restarts) only where the result
would be the start itself or the last iterate is off the working branch.
"""
import numpy as np

from .. import branch
from ..ik import OK, arm_ik


def on_branch(prob, legs, poses):
    """True when every module of (legs, poses) (n, dof) is on its working branch."""
    return not branch.off_working_branch(prob.arm, legs[None], poses[None], engine=prob.ik_opts["engine"]).any()


def checked_path(prob, start, iterate, on_branch_index):
    """(plain solve ArmIK, accepted states [fast._State or fast._Kept], index of the result) of
    the fast route; states None where the plain solve does not reach the target on the working
    branch.  ``iterate(poses)``: the accepted states from the plain solve's poses;
    ``on_branch_index(states)``: the index of the last one on the working branch (0: the start,
    which the caller has checked).  The plain solve returned is the checked one (branch
    "working") except where the last iterate passed its own check (then "tracked")."""
    ik = arm_ik(prob.arm, prob.target, start, branch="tracked", restart=False, **prob.ik_opts)
    path = None
    if int(ik.status) == OK:
        path = iterate(np.asarray(ik.poses, float))
        if len(path) > 1 and on_branch(prob, path[-1].r, path[-1].q):
            return ik, path, len(path) - 1
    checked = arm_ik(prob.arm, prob.target, start, branch="working", **prob.ik_opts)
    if int(checked.status) != OK:
        return checked, None, 0
    if path is None or not (np.array_equal(checked.legs, ik.legs) and np.array_equal(checked.poses, ik.poses)):
        path = iterate(np.asarray(checked.poses, float))  # (a restarted start: iterate from it)
        return checked, path, on_branch_index(path)
    return checked, path, on_branch_index(path[:-1]) if len(path) > 1 else 0  # (the last: off the branch)
