"""Toy module types for tests of type-generic code: :class:`Toy3P` (sizes named L, l),
:class:`Toy3PNamed` (the same with sizes named base, lift), and :func:`registered`.

Not part of shrm: it lives with the tests so that generic code (arm/, io/, viz/, sweep/)
can be run on a second type whose kinematics are known in closed form.  Use::

    from toytype import Toy3P, registered

    with registered():          # the toy types in shrm.modules.MODULE_TYPES for the block
        ...

or the pytest fixture ``toy_registered`` of :mod:`toytype.fixtures`.
"""
from .module import Toy3P, Toy3PNamed, registered

__all__ = ["Toy3P", "Toy3PNamed", "registered"]
