"""Compiled (numba) twins of :mod:`shrm.numerics`: angles and small linear algebra."""
from ..._numba_cache import guard

guard()
