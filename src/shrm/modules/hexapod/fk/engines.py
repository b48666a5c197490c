"""The two engines of the 6-UPS forward kinematics: the kernel files :mod:`._kernels` (the
tracker) and :mod:`._post` (the end-point processing) compiled by numba (extra ``fast``), or the
same files run as plain Python on numpy arrays (a reference, about a thousand times slower: the
arithmetic is written once, STYLE habit 8)."""
import functools
import importlib.util
import pathlib

from ....engine import resolve


@functools.lru_cache(maxsize=4)
def kernels(engine=None, part="_kernels"):
    """The kernel module ``part`` (``"_kernels"``, the tracker, or ``"_post"``, the end-point
    processing) of ``engine`` (None, "auto", "numba" or "numpy"; see :func:`shrm.engine.resolve`)
    and the engine's name: (module, "numba" | "numpy")."""
    name = resolve(engine)
    if name == "numba":
        return importlib.import_module(f"{__package__}.{part}"), name
    path = pathlib.Path(__file__).with_name(f"{part}.py")
    spec = importlib.util.spec_from_file_location(f"{__package__}.{part}_pure", path)
    module = importlib.util.module_from_spec(spec)
    module._PURE = True
    spec.loader.exec_module(module)
    return module, name
