"""Forward kinematics of one module: every assembly mode, and tracking from a previous pose.

Method (docs/derivation.md, derivation/resultant.py): eliminate lambda and beta from the leg
equations (paper Eqs. 7a-7c, corrected) to a univariate polynomial of degree 24 in Z, even
in Z (degree 12 in w = Z**2).  Its 24 complex roots are found as eigenvalues of the companion
matrix in w (for legs longer than about 4 L, of the same polynomial in w and in a shifted
variable, each for the roots where it is well conditioned: :mod:`.polynomial`); for each
(near-)real root, beta follows from Eq. (7b) (a line meeting the unit circle in (cos beta,
sin beta)) and lambda from cos(lambda) = Q(Z) - cos(beta) and Eq. (7a);
every candidate is then polished by Newton's method on the three raw leg equations (Eq. 5),
and reported only when its residual max_j |r_j(pose) - r_j| is at most ``tol`` (m).

Engines (:mod:`shrm.engine`): with numba installed (extra ``fast``) the same steps run in a
compiled kernel (:mod:`._kernels`: Aberth-Ehrlich roots in w instead of companion
eigenvalues, one Newton polish per +/- root pair); ``engine="numpy"`` is this file's code.

Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...argcheck import check_option
from .checks import check_module_input
from ...engine import resolve
from ._engine import kernels
from ...errors import NoRealModeError, ShrmError
from ...tolerances import DEDUPE_TOL_DEFAULT, POLISH_MAX_ITER_DEFAULT, RESIDUAL_TOL_DEFAULT
from .tolerances import (COUNT_MARGIN, DEDUPE_ROUNDING_FACTOR, IMAG_TOL_DEFAULT, LOOSE_IMAG_TOL_DEFAULT,
                         LOOSE_REACH_DEFAULT, RESIDUAL_ROUNDING_ULPS)
from .count import count_flags, long_leg_cluster_roots
from .result import ModuleFKResult
from .scale import check_proportions, row_text, scale_poses, scale_roots, scaled, size_exponents, unit_tolerance
from .scale import groups  # noqa: F401  (tests/test_certify_fk_all_split.py reads it here)
from .fk_numpy import _module_fk_all_numpy
from .polynomial import (N_ROOTS, _companion_roots_w, combine_roots, long_legs, polynomial_coefficients,
                         polynomial_roots_w, shifted_coefficients)


def module_fk_all(L, l, legs, tol=None, *, imag_tol=IMAG_TOL_DEFAULT,
                  loose_imag_tol=LOOSE_IMAG_TOL_DEFAULT, loose_reach=LOOSE_REACH_DEFAULT,
                  dedupe_tol=DEDUPE_TOL_DEFAULT, max_iter=POLISH_MAX_ITER_DEFAULT, engine=None, out=None,
                  certify=False):
    """Every real assembly mode of 2-UPS/PS+RPS modules with given leg lengths.

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    legs : array-like, shape (..., 3)
        Leg lengths (r1, r2, r3) (m).
    tol : float or None
        A mode is reported only when its leg residual max_j |r_j(pose) - r_j| <= tol (m).
        None (default): ``shrm.tolerances.RESIDUAL_TOL_DEFAULT`` (1e-10 m) for modules with L
        in [0.25, 2] m, and that bound scaled with the module (by the power of two 2**k near
        L, :mod:`shrm.modules.ups_ps_rps.scale`) for others: the same modes at any scale.
        Legs so long that their rounding level reaches that bound (from about 7e3 m in the
        module's units) raise the default to RESIDUAL_ROUNDING_ULPS eps r (r the longest leg,
        :func:`rounding_floors`), and a given ``tol`` below it is a ShrmError.
    imag_tol : float
        Roots with |Im Z| <= imag_tol * max(|Z|, L) are tried as real (near-double roots are
        perturbed off the real axis by rounding); Newton then decides.  One root of each
        conjugate pair up to ``loose_imag_tol`` is tried too (a tight cluster of real
        roots can come out as complex pairs); a failure there is no alarm.
    loose_imag_tol : float
        See ``imag_tol`` (relative, default 1e-3).
    loose_reach : float
        The mode polished from such a root (beyond ``imag_tol``) counts only when its Z is
        within loose_reach * |Im Z| of Re Z (default 10): a cluster's real modes lie that
        close (0.01-0.7 |Im Z| in the cases of tests/test_batch_clusters.py), while from a
        genuinely complex root Newton goes to some other root's mode, 0.1-1 max(|Z|, L) away
        (docs/performance.md).
    dedupe_tol : float
        Candidates closer than this (Z/L and rad) are one mode; no two reported modes are
        closer (:mod:`shrm.modules.ups_ps_rps.count`).  Raised to DEDUPE_ROUNDING_FACTOR eps
        (r/L)**2 where that is larger (legs from about 5e3 L on: the rounding level of the
        angles there, :func:`rounding_floors`).
    max_iter : int
        Newton iteration cap.
    engine : {None, "auto", "numba", "numpy"}
        Compiled kernel or numpy reference (:mod:`shrm.engine`; None: the current default,
        see :func:`shrm.use_engine`); same modes either way.
    out : ModuleFKResult or tuple of 4 arrays, optional
        Arrays to write the result into, e.g. the result of an earlier call on a batch of the
        same shape (a sweep in chunks, a control loop): ``roots`` complex128 (..., 24),
        ``poses`` float64 (..., 24, 3), ``valid`` bool (..., 24), ``residual`` float64
        (..., 24), C-contiguous and writeable, with the batch shape of the inputs.  Every
        entry is overwritten.  Saves allocating (and first touching) about 1.2 kB of output
        per module.
    certify : bool
        False (default): the float path above.  True: every real mode proven instead
        (docs/certification.md; needs python-flint, extra ``certify``): the exact polynomial
        from the float inputs, proven enclosures of all its roots, the modes of the real ones
        in ball arithmetic, at any scale (a module outside the unit band is certified as its
        copy scaled by a power of two, exactly, and the answer scaled back).  ``tol`` and the
        root and Newton settings are checked but not used; ``engine`` must still be a valid
        name (not used); ``out`` is refused.  About a millisecond per module.  Only a bool.

    Returns
    -------
    ModuleFKResult
        ``roots`` (..., 24) complex, ``poses`` (..., 24, 3), ``valid`` (..., 24),
        ``residual`` (..., 24); unpacks as a tuple in that order.  ``count_certain`` (...)
        is False where the count may be off by rounding (roots nearly meeting at the real
        axis, ``shrm.modules.ups_ps_rps.tolerances.COUNT_MARGIN``; :mod:`shrm.modules.ups_ps_rps.count`; for
        long legs the roots of the shifted polynomial measured in its variable u,
        :func:`~shrm.modules.ups_ps_rps.count.long_leg_cluster_roots`), and
        ``near_singular`` (..., 24) marks the modes of such roots.  With ``out``, a result
        holding those arrays.  ``engine`` says which engine made it.  With ``certify=True`` a
        :class:`~.certify.result.CertifiedFKResult` (``engine="certified"``), which adds
        ``count`` (...,) (proven number of real modes), ``radius`` (..., 24) (enclosure
        radius of each mode, Z/L and rad) and ``precision_bits`` (...,).
    """
    L, l, legs = check_module_input(L, l, legs, where="module_fk_all")
    check_proportions(L, l, legs, "module_fk_all")
    tol, *options = _check_options(tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter)
    if _check_certify(certify):
        from .certify.driver import certified_fk_all
        return certified_fk_all(L, l, legs, engine=engine, out=out)
    if out is not None:
        out = _check_out(out, L.shape)
    eng = resolve(engine)
    k = size_exponents(L)
    if k is None and not _needs_floors(L, legs):  # every module in the unit band, legs not long: solved as given
        return _fk_all_unit(eng, L, l, legs, RESIDUAL_TOL_DEFAULT if tol is None else tol, tuple(options), out)
    return _fk_all_scaled(eng, L, l, legs, tol, tuple(options), np.zeros(L.shape, int) if k is None else k, out)


def _check_certify(certify):
    """module_fk_all's ``certify`` as a bool (a Python or numpy bool only), or a ShrmError."""
    if not isinstance(certify, (bool, np.bool_)):
        raise ShrmError(f"module_fk_all: certify must be True or False, got {certify!r}")
    return bool(certify)


def _fk_all_scaled(eng, L, l, legs, tol, options, k, out):
    """module_fk_all of checked modules some of which lie outside the unit band (k from
    :func:`.scale.size_exponents`) or have long legs (:func:`rounding_floors`): solved in units
    of 2**k (module docstring of .scale), one call of :func:`_fk_all_unit` per distinct pair
    of tolerances (leg residual, dedupe distance), the answers scaled back."""
    shape, n = L.shape, L.size
    k = k.reshape(n)
    Lu, lu = scaled(L.reshape(n), -k), scaled(l.reshape(n), -k)
    legsu = scaled(legs.reshape(n, 3), -k)
    tol_u = unit_tolerance(tol, RESIDUAL_TOL_DEFAULT, k)
    res_floor, angle_floor = rounding_floors(Lu, legsu)
    if tol is None:
        tol_u = np.maximum(tol_u, res_floor)
    else:
        _check_tol_floor(tol, tol_u, res_floor, legs.reshape(n, 3), shape)
    imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter = options
    ded = np.maximum(dedupe_tol, angle_floor)
    parts = _empty_parts(n)
    pairs, inv = np.unique(np.stack([tol_u, ded], -1), axis=0, return_inverse=True)
    for j, (t, d) in enumerate(pairs):
        rows = np.flatnonzero(inv.reshape(-1) == j)
        r = _fk_all_unit(eng, Lu[rows], lu[rows], legsu[rows], float(t),
                         (imag_tol, loose_imag_tol, loose_reach, float(d), max_iter), None)
        _scale_back_into(parts, rows, r, k[rows])
    return _scaled_result(parts, shape, eng, out)


def rounding_floors(L, legs):
    """The rounding level of modules L (n,), legs (n, 3), in the module's units (L in the unit
    band): (residual floor (n,) m, dedupe floor (n,) Z/L and rad), each a power of two, 0
    where it is below RESIDUAL_TOL_DEFAULT (resp. DEDUPE_TOL_DEFAULT) and so changes nothing.

    A leg r is a double: the squared legs the residual is computed from round at eps r**2, so
    a polished mode's residual is about eps r (at most 3.5 eps r measured) and reaches
    RESIDUAL_TOL_DEFAULT from r ~ 1e5 m on; and where an angle moves the legs by only ~ L l / r
    per radian (beta near +/- pi/2), the legs' rounding leaves it uncertain by ~ eps (r/L)**2 rad
    (copies of one mode up to 1.4 eps (r/L)**2 apart measured).  Floors: RESIDUAL_ROUNDING_ULPS
    eps r and DEDUPE_ROUNDING_FACTOR eps (r/L)**2 (r the longest leg), rounded up to a power
    of two (few distinct values, so few calls of the engines)."""
    r = legs.max(-1)
    eps = np.finfo(float).eps
    res = _pow2_ceil(RESIDUAL_ROUNDING_ULPS * eps * r)
    ang = _pow2_ceil(DEDUPE_ROUNDING_FACTOR * eps * (r / L) ** 2)
    return np.where(res > RESIDUAL_TOL_DEFAULT, res, 0.0), np.where(ang > DEDUPE_TOL_DEFAULT, ang, 0.0)


def _pow2_ceil(x):
    """The smallest power of two >= x > 0 (elementwise)."""
    m, e = np.frexp(x)
    return np.ldexp(1.0, np.where(m == 0.5, e - 1, e))


def _needs_floors(L, legs):
    """Whether any module (all in the unit band) may have legs long enough for
    :func:`rounding_floors` to matter (a bound from the longest leg and the largest leg / L:
    the power-of-two rounding at most doubles a floor)."""
    if legs.size == 0:
        return False
    eps = np.finfo(float).eps
    r = float(legs.max())
    rho = float((legs.max(-1) / L).max())
    return (2.0 * RESIDUAL_ROUNDING_ULPS * eps * r > RESIDUAL_TOL_DEFAULT or
            2.0 * DEDUPE_ROUNDING_FACTOR * eps * rho * rho > DEDUPE_TOL_DEFAULT)


def _check_tol_floor(tol, tol_u, floor, legs, shape):
    """A ShrmError naming the first module whose given ``tol`` (m; tol_u in its units) is below
    its residual floor (:func:`rounding_floors`): no mode could be reported there."""
    bad = (floor > 0) & (tol_u < floor)
    if not bad.any():
        return
    i = int(np.flatnonzero(bad)[0])
    f = float(floor[i] * tol / tol_u[i])
    raise ShrmError(f"module_fk_all{row_text(shape, i)}: tol = {tol:g} m is below the rounding level of legs of "
                    f"{float(legs[i].max()):g} m ({RESIDUAL_ROUNDING_ULPS:g} eps r): give tol >= {f:.3g} m, or None")


def _empty_parts(n):
    """The flat arrays a scaled solve fills: roots, poses, valid, residual, count_certain, near_singular."""
    return (np.empty((n, N_ROOTS), complex), np.empty((n, N_ROOTS, 3)), np.empty((n, N_ROOTS), bool),
            np.empty((n, N_ROOTS)), np.empty(n, bool), np.empty((n, N_ROOTS), bool))


def _scale_back_into(parts, rows, r, kr):
    """The unit-scale result ``r`` of the flat ``rows`` written into ``parts``, lengths times 2**kr."""
    roots, poses, valid, residual, certain, near = parts
    roots[rows], poses[rows] = scale_roots(r.roots, kr), scale_poses(r.poses, kr)
    valid[rows], residual[rows] = r.valid, scaled(r.residual, kr)
    certain[rows], near[rows] = r.count_certain, r.near_singular


def _scaled_result(parts, shape, eng, out):
    """The ModuleFKResult of the filled ``parts`` in the batch ``shape`` (written into ``out`` when given)."""
    roots, poses, valid, residual, certain, near = parts
    arrays = (roots.reshape(shape + (N_ROOTS,)), poses.reshape(shape + (N_ROOTS, 3)),
              valid.reshape(shape + (N_ROOTS,)), residual.reshape(shape + (N_ROOTS,)))
    if out is not None:
        for a, b in zip(out, arrays):
            a[...] = b
        arrays = tuple(out)
    return ModuleFKResult(*arrays, engine=eng, count_certain=certain.reshape(shape),
                          near_singular=near.reshape(shape + (N_ROOTS,)))


def _fk_all_unit(eng, L, l, legs, tol, options, out):
    """module_fk_all of checked modules, solved as given (tol in m, options the checked
    keywords after it), by the engine ``eng``."""
    imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter = options
    kern = kernels(eng)
    long = long_legs(np.reshape(L, -1), np.reshape(legs, (-1, 3)))  # (flat: the rows of long legs)
    if kern is not None:
        res, certain, near = _module_fk_all_kernel(kern, L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach,
                                                   dedupe_tol, max_iter, out, long)
    else:
        res = _module_fk_all_numpy(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter)
        if out is not None:
            for a, b in zip(out, res):
                a[...] = b
            res = out
        certain, near = _count_flags(L, res.roots, res.valid)
    certain, near = _long_leg_flags(L, l, legs, res.roots, res.valid, certain, near, long)
    return ModuleFKResult(*res, engine=eng, count_certain=certain, near_singular=near)


def _long_leg_flags(L, l, legs, roots, valid, certain, near, long):
    """(count_certain, near_singular) with the rows of long legs (``long``, flat: polynomial.long_legs)
    made anew by :func:`.count.long_leg_cluster_roots` (either engine); the others unchanged."""
    shape = np.shape(L)
    Lf, legsf = np.reshape(L, -1), np.reshape(legs, (-1, 3))
    rows = np.flatnonzero(long)
    if rows.size == 0:
        return certain, near
    c = shifted_coefficients(Lf[rows], np.reshape(l, -1)[rows], legsf[rows])[1]
    v = np.reshape(valid, (-1, N_ROOTS))[rows]
    cl = long_leg_cluster_roots(np.reshape(roots, (-1, N_ROOTS))[rows], v, Lf[rows], c)
    certain, near = np.array(certain).reshape(-1), np.array(near).reshape(-1, N_ROOTS)
    certain[rows], near[rows] = ~cl.any(-1), cl & v
    return certain.reshape(shape), near.reshape(shape + (N_ROOTS,))


def _count_flags(L, roots, valid):
    """(count_certain, near_singular) of :mod:`.count`, numpy engine (the kernels compute them
    in :func:`fk_all`)."""
    shape = np.shape(L)
    n = int(np.prod(shape, dtype=np.int64))
    certain, near = count_flags(np.asarray(L, dtype=float).reshape(n), np.reshape(roots, (n, N_ROOTS)),
                                np.reshape(valid, (n, N_ROOTS)))
    return certain.reshape(shape), near.reshape(shape + (N_ROOTS,))


def _check_options(tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter):
    """module_fk_all's keyword options checked (finite, loose_reach may be inf: no reach rule;
    tolerances > 0 or >= 0; max_iter an integer >= 0), or a ShrmError naming the option."""
    w = "module_fk_all"
    return (None if tol is None else check_option(tol, "tol", w, positive=True),
            check_option(imag_tol, "imag_tol", w, minimum=0.0),
            check_option(loose_imag_tol, "loose_imag_tol", w, minimum=0.0),
            check_option(loose_reach, "loose_reach", w, minimum=0.0, finite=False),
            check_option(dedupe_tol, "dedupe_tol", w, minimum=0.0),
            check_option(max_iter, "max_iter", w, integer=True, minimum=0))


def _check_out(out, shape):
    """module_fk_all's ``out`` as a ModuleFKResult, or a ShrmError saying what is wrong."""
    try:
        arrays = tuple(out)
    except TypeError:
        arrays = ()
    if len(arrays) != 4 or not all(isinstance(a, np.ndarray) for a in arrays):
        raise ShrmError("out must be a ModuleFKResult or a tuple of 4 arrays (roots, poses, valid, residual)")
    want = (("roots", np.complex128, shape + (N_ROOTS,)), ("poses", np.float64, shape + (N_ROOTS, 3)),
            ("valid", np.bool_, shape + (N_ROOTS,)), ("residual", np.float64, shape + (N_ROOTS,)))
    for a, (name, dtype, shp) in zip(arrays, want):
        if a.dtype != dtype or a.shape != shp:
            raise ShrmError(f"out.{name} must be {np.dtype(dtype).name} of shape {shp}, got {a.dtype.name} {a.shape}")
        if not (a.flags.c_contiguous and a.flags.writeable):
            raise ShrmError(f"out.{name} must be C-contiguous and writeable")
    if len({id(a) for a in arrays}) != 4 or any(
            np.shares_memory(a, b) for i, a in enumerate(arrays) for b in arrays[i + 1:]):
        raise ShrmError("the arrays of out must not overlap")
    return ModuleFKResult(*arrays)


def _module_fk_all_kernel(kern, L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                          out=None, long=None):
    """The compiled fk_all of modules L, l (...,), legs (..., 3) (m): (result arrays, count_certain,
    near_singular); ``long``: the flat rows of long legs (polynomial.long_legs; None: computed)."""
    shape = L.shape
    Lf = np.ascontiguousarray(L, dtype=float).reshape(-1)
    lf = np.ascontiguousarray(l, dtype=float).reshape(-1)
    legsf = np.ascontiguousarray(legs, dtype=float).reshape(-1, 3)
    n = Lf.shape[0]
    if out is None:
        roots = np.empty((n, N_ROOTS), complex)
        poses = np.empty((n, N_ROOTS, 3))
        valid = np.empty((n, N_ROOTS), bool)
        residual = np.empty((n, N_ROOTS))
    else:  # C-contiguous (_check_out): these are views
        roots = out.roots.reshape(n, N_ROOTS)
        poses = out.poses.reshape(n, N_ROOTS, 3)
        valid = out.valid.reshape(n, N_ROOTS)
        residual = out.residual.reshape(n, N_ROOTS)
    status = np.empty(n, np.int64)
    certain = np.empty(n, bool)
    near = np.empty((n, N_ROOTS), bool)
    opts = (float(tol), float(imag_tol), float(loose_imag_tol), float(loose_reach), float(dedupe_tol), int(max_iter),
            COUNT_MARGIN)
    long = long_legs(Lf, legsf) if long is None else long
    if not long.any():
        kern.fk_all(Lf, lf, legsf, *opts, roots, poses, valid, residual, certain, near, status)
    else:  # long legs: their roots from two polynomials (polynomial.py), the others in the lanes as usual
        short = np.flatnonzero(~long)
        if short.size:
            sub = (roots[short], poses[short], valid[short], residual[short], certain[short], near[short],
                   status[short])
            kern.fk_all(Lf[short], lf[short], legsf[short], *opts, *sub)
            roots[short], poses[short], valid[short], residual[short], certain[short], near[short], status[short] = sub
        _from_w(kern, np.flatnonzero(long), _long_roots_w(kern, Lf[long], lf[long], legsf[long]), Lf, lf, legsf,
                opts, roots, poses, valid, residual, certain, near)
        status[long] = kern.OK
    bad = np.flatnonzero(status != kern.OK)
    if bad.size:  # Aberth did not converge: roots in w from the companion eigenvalues
        _from_w(kern, bad, polynomial_roots_w(Lf[bad], lf[bad], legsf[bad]), Lf, lf, legsf, opts, roots, poses, valid,
                residual, certain, near)
    flags = certain.reshape(shape), near.reshape(shape + (N_ROOTS,))
    if out is not None:
        return (out, *flags)
    return (ModuleFKResult(roots=roots.reshape(shape + (N_ROOTS,)), poses=poses.reshape(shape + (N_ROOTS, 3)),
                           valid=valid.reshape(shape + (N_ROOTS,)), residual=residual.reshape(shape + (N_ROOTS,))),
            *flags)


def _from_w(kern, rows, W, L, l, legs, opts, roots, poses, valid, residual, certain, near):
    """kern.fk_all_from_w of the flat ``rows`` with their roots in w ``W`` (len(rows), 12), into
    the flat outputs."""
    sub = (roots[rows], poses[rows], valid[rows], residual[rows], certain[rows], near[rows])
    kern.fk_all_from_w(L[rows], l[rows], legs[rows], np.ascontiguousarray(W, dtype=complex), *opts, *sub)
    roots[rows], poses[rows], valid[rows], residual[rows], certain[rows], near[rows] = sub


def _long_roots_w(kern, L, l, legs):
    """polynomial_roots_w of modules with long legs (n,), compiled engine: the roots of both
    polynomials from the lane Aberth iteration (kern.poly_roots; companion eigenvalues where
    it does not converge), combined as polynomial.combine_roots does."""
    n = L.shape[0]
    a, c = shifted_coefficients(L, l, legs)
    A = np.ascontiguousarray(np.concatenate([polynomial_coefficients(L, l, legs), a]))
    W = np.empty((2 * n, 12), complex)
    status = np.empty(2 * n, np.int64)
    kern.poly_roots(A, W, status)
    bad = status != kern.OK
    if bad.any():
        W[bad] = _companion_roots_w(A[bad])
    return combine_roots(W[:n], W[n:] + c[:, None], c)


def module_modes(L, l, legs, tol=None, *, where="module", **kwargs):
    """All real assembly modes of one module, sorted by Z.

    Returns (roots (24,) complex, modes (m, 3), residuals (m,)).  Raises
    :class:`NoRealModeError` naming ``where`` when there is none.
    """
    res = module_modes_result(L, l, legs, tol, where=where, **kwargs)
    modes, resid = res.modes()
    return res.roots, modes, resid


def module_modes_result(L, l, legs, tol=None, *, where="module", **kwargs):
    """The :class:`ModuleFKResult` of one module (its flags too), or :class:`NoRealModeError`
    naming ``where`` when it has no real mode."""
    res = module_fk_all(L, l, legs, tol, **kwargs)
    if not res.valid.any():
        raise no_real_mode_error(where, L, l, legs)
    return res


def no_real_mode_error(where, L, l, legs):
    """The :class:`NoRealModeError` of a module ``where`` (sizes and legs in m) without a real mode."""
    return NoRealModeError(f"{where}: leg lengths {np.asarray(legs, dtype=float).tolist()} m admit no real "
                           f"assembly mode (L = {float(L)} m, l = {float(l)} m)")
