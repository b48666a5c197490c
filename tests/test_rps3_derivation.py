"""derivation/rps3.py's checks (sympy): the sides, the exact univariate against the code's
coefficients, the two rotation families."""
import importlib.util

from conftest import ROOT

spec = importlib.util.spec_from_file_location("derivation_rps3", ROOT / "derivation" / "rps3.py")
deriv = importlib.util.module_from_spec(spec)
spec.loader.exec_module(deriv)


def test_sides_are_the_codes_biquadratics():
    deriv.check_sides()


def test_univariate_is_the_exact_resultant():
    deriv.check_univariate(n=2, seed=4)


def test_rotation_families():
    deriv.check_quaternion()
