"""Follow-the-leader: the arm inserted along a curve, every module's centre on the curve the tip
traced (docs/redundancy.md, "Follow-the-leader"): :func:`follow_the_leader`, its
:class:`FollowResult` and the :class:`LeaderCurve`."""
from .curve import LeaderCurve
from .follow import follow_the_leader
from .result import STATUSES, FollowResult

__all__ = ["FollowResult", "LeaderCurve", "STATUSES", "follow_the_leader"]
