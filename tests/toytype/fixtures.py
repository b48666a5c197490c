"""pytest fixtures of the toy type: ``toy_registered`` (Toy3P registered for one test).

Use in a test module: ``from toytype.fixtures import toy_registered  # noqa: F401``.
"""
import pytest

from .module import registered


@pytest.fixture
def toy_registered():
    """The toy types in shrm.modules.MODULE_TYPES during the test (yields Toy3P)."""
    with registered() as cls:
        yield cls
