"""Whole-arm inverse kinematics (:func:`arm_ik`): end pose in, leg lengths out (docs/ik.md)."""
from .result import AT_LIMIT, MAX_ITER, OK, OTHER_BRANCH, SINGULAR, STATUS_NAMES, UNREACHABLE, ArmIK
from .solve import arm_ik

__all__ = ["AT_LIMIT", "MAX_ITER", "OK", "OTHER_BRANCH", "SINGULAR", "STATUS_NAMES", "UNREACHABLE", "ArmIK", "arm_ik"]
