"""The certified forward kinematics of 3-RPS modules (``fk_all(..., certify=True)``): :func:`.driver.certified_fk_all`."""
from .driver import certified_fk_all

__all__ = ["certified_fk_all"]
