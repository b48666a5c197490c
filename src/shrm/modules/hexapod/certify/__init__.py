"""Certified forward kinematics of the 6-UPS (Gough-Stewart) hexapod: approximate poses in,
proven boxes and a proven real count out (:func:`.driver.certify_solutions`;
docs/hexapod-certify.md)."""
from .driver import certify_solutions
from .result import CertifiedHexapodResult

__all__ = ["CertifiedHexapodResult", "certify_solutions"]
