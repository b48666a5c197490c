"""The vocabulary of arithmetic written once for both engines.

A *shared* function (``..._cs`` by convention) is arithmetic only: + - * / **, comparisons,
``abs``, ``&`` and ``|`` on comparisons, and the primitives below for everything else -- no
Python ``if`` on values, no loops, no indexing.  numpy runs it on arrays with the definitions
here (elementwise, broadcasting); the compiled engine compiles the *same function* for scalars
with the scalar definitions of :mod:`shrm.numerics._kernels.bind`, which are what the kernels
were written with (``a if c else b``, the builtins ``max``/``min``, ``math.sqrt`` ...).  So a
formula exists once, and a change to it reaches both engines.

Semantics to keep in mind: both definitions of ``select`` evaluate both branches (write
branches that are safe to evaluate: numpy runs shared functions under ``np.errstate`` where
needed, the kernels compile them with ``error_model="numpy"`` where they divide by zero), and
``fmax``/``fmin`` differ on NaN (numpy propagates NaN; the builtins return their first
argument when a comparison with NaN is false).  Shared functions are written so that this
difference cannot change a result that is not NaN anyway.
"""
import numpy as np

#: select(c, a, b): a where c holds, else b
select = np.where
#: larger / smaller of two values
fmax = np.maximum
fmin = np.minimum
sqrt = np.sqrt
atan2 = np.arctan2
isfinite = np.isfinite
logical_not = np.logical_not

PRIMITIVES = ("select", "fmax", "fmin", "sqrt", "atan2", "isfinite", "logical_not")
