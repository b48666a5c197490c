"""The arm's redundancy used: obstacles and secondary objectives in the task's null space
(:func:`arm_ik_redundant`, docs/redundancy.md)."""
from .objectives import OBJECTIVES
from .result import BLOCKED, NO_CLEARANCE, RedundantIK
from .solve import arm_ik_redundant

__all__ = ["BLOCKED", "NO_CLEARANCE", "OBJECTIVES", "RedundantIK", "arm_ik_redundant"]
