"""Named tolerances of the 6-UPS module type, with their units (the general ones and the
conventions of units are in :mod:`shrm.tolerances`)."""

#: 1 (relative to the absolute evaluation).  Bound of the rounding error of every double
#: evaluation of the 6-UPS Study system, its Jacobian and the products with the approximate
#: inverse Y, relative to the same program evaluated on absolute values (2^-45 = 256 u; the
#: programs have depth <= 24, each step within 3 u: 72 u).  Every computed upper bound is
#: also multiplied by (1 + this) (outward rounding) (:mod:`shrm.modules.hexapod.certify.krawczyk`).
HEXAPOD_CERTIFY_ROUNDING = 2.0**-45

#: units of the platform scale (a power of two m).  Added to every computed upper bound, so that
#: underflow (results below 2^-1022) cannot make a bound too small.
HEXAPOD_CERTIFY_TINY = 2.0**-960

#: 1.  Newton steps at most (complex double, not rigorous) that polish each approximate solution
#: before its certification; from approximations accurate to 1e-6 three give full precision,
#: from rougher ones (1e-2) about six.
HEXAPOD_CERTIFY_NEWTON_STEPS = 8

#: 1 (relative to max(1, |x|)).  Those Newton steps stop once no coordinate moves by more than
#: this: Newton converges quadratically, so the next step would be below the rounding level (or
#: once a step below its square root no longer falls fourfold: the rounding level of an
#: ill-conditioned solution, e.g. Dietmaier's, ~1e-11).
HEXAPOD_CERTIFY_NEWTON_STOP = 2.0**-40

#: 1 (|Im x| / max(1, |x|), max over the 8 Study coordinates).  An approximate solution this
#: close to the reals is certified first in a box centred on its real part (proving a real
#: solution); a heuristic only: a wrong guess fails and the complex box is tried.
HEXAPOD_CERTIFY_REAL_SEED = 1e-6

#: 1 (units of the Study coordinates: e in 1, g in the platform scale).  A certified box wider
#: than this is polished again (Newton from its mid) and retested; the tighter box replaces it
#: when it lies inside it (the same solution), so that the reported floats are accurate.
HEXAPOD_CERTIFY_TIGHT_RADIUS = 2.0**-30

#: 1 (a fraction of the box radius).  ... but only when a Newton step from its mid is at least
#: this part of its radius: a box wide from the rounding bound alone (an ill-conditioned
#: solution, e.g. Dietmaier's) is not helped by Newton.
HEXAPOD_CERTIFY_TIGHT_STEP = 1.0 / 16

#: 1.  The box radius tried is this times the Newton-step bound |Y F(m)| / (1 - |I - Y J(m)|).
HEXAPOD_CERTIFY_RADIUS_FACTOR = 2.0

#: rad.  Below this rotation angle the hexapod's quaternion of a rotation vector takes
#: sin(t/2)/t from its series 1/2 - t^2/48 (exact to rounding there: the next term is t^4/3840)
#: (:mod:`shrm.modules.hexapod.geometry`).
HEXAPOD_SERIES_ANGLE = 1e-4

#: 1.  Below this |v| of a unit quaternion (w, v) its rotation vector is 2 v / |w| (the arctan's
#: series; its error ~|v|^3 is below rounding) (:mod:`shrm.modules.hexapod.geometry`).
HEXAPOD_SERIES_SIN = 1e-8

#: 1.  Two base (or two platform) joints of a hexapod closer than this times the joints'
#: circumradius are one point: a design the type refuses (:mod:`shrm.modules.hexapod.checks`).
HEXAPOD_JOINT_GAP_REL = 1e-6

#: 1.  Base (or platform) joints whose centred point set has its second singular value below
#: this times their circumradius lie on one line: the hexapod is singular at every pose.
HEXAPOD_COLLINEAR_REL = 1e-6
#: m.  The largest joint coordinate of a hexapod, and the largest leg (with the proportions of
#: SIZE_RATIO_MAX): the type computes squared lengths in double precision, which overflow near
#: 1e154 m; 2**300 m (~2e90) leaves room for every product of its equations.
HEXAPOD_LENGTH_MAX = 2.0 ** 300

#: 1.  A hexapod whose sigma_min (:func:`shrm.modules.hexapod.jacobian.leg_sigma_min`) at its
#: home pose for the config's legs is below this is a singular design (refused by its config).
HEXAPOD_DESIGN_SIGMA_MIN = 1e-6

#: 1.  A hexapod whose sigma_min is below this at every one of the fixed poses of
#: :func:`shrm.modules.hexapod.checks.check_architecture` is architecturally singular (singular
#: at every pose: e.g. planar base and platform related by an affine map); a design that is not
#: has sigma_min of order 0.1 there, a singular one rounding (1e-16).
HEXAPOD_ARCHITECTURE_SIGMA_MIN = 1e-8

#: 1.  Newton on a hexapod's six leg equations (:mod:`shrm.modules.hexapod.track`, its kernel)
#: stops once its step (position / unit of length, rotation in rad) is below this.
HEXAPOD_NEWTON_STEP_TOL = 1e-15

#: 1.  ... or once every leg residual is below this times the unit of length (rounding level).
HEXAPOD_NEWTON_RES_STOP = 1e-14

#: 1.  A real forward solution is polished until every leg reproduces to this relative to its length.
HEXAPOD_FK_LEG_RTOL = 1e-12

#: 1.  Newton's corrector along a homotopy path stops once its step is below this times |x|.
HEXAPOD_FK_CORRECTOR_TOL = 1e-5

#: 1.  The corrector's step must fall below this times |x| after its first iteration, or the
#: step in t is refused (keeps the predictor inside Newton's basin: no path jumping).
HEXAPOD_FK_CORRECTOR_FIRST = 0.3

#: homotopy time.  First step of a path, t in [0, 1].
HEXAPOD_FK_STEP0 = 0.1

#: 1.  Factor on a path's step after a corrector of 1, 2, 3 Newton iterations (the corrector
#: also stops once |step|^2 / |previous step|, the next step's estimate, is below
#: HEXAPOD_FK_CORRECTOR_TOL |x|: docs/hexapod-fk.md, the measured variants).
HEXAPOD_FK_STEP_GROWTH = (3.0, 1.6, 1.0)

#: homotopy time.  A path whose step falls below this before t = 1 is ended there (a singular
#: end point: a multiple solution, or one going to infinity) and flagged.
HEXAPOD_FK_STEP_MIN = 1e-9

#: steps.  Cap on the accepted + refused steps of one path.
HEXAPOD_FK_MAX_STEPS = 4000

#: Newton iterations at t = 1 after a path arrives (complex, on the patch).
HEXAPOD_FK_END_ITER = 6

#: homotopy time.  A path that stalls before 1 - this is a failed path (retracked); one that
#: stalls closer to t = 1 ends at a singular point (at infinity, or a multiple solution).
HEXAPOD_FK_END_ZONE = 1e-2

#: 1.  An end point whose normalised Study parameters have |Im| below this times their size
#: is real beyond doubt (a regular end point converges to rounding); up to
#: HEXAPOD_FK_REAL_TRY_TOL it is tried and, if real, flagged uncertain (a near-real pair).
HEXAPOD_FK_REAL_TOL = 1e-9

#: 1.  An end point with |e.e| below this times |x|^2 is a solution at infinity (no rotation):
#: paths to infinity end at ~1e-20 (rounding), while regular finite solutions far away (|p| ~ 1e3
#: platform sizes on planar designs) end at ~1e-8 (benchmarks/hexapod_fk_census.py, measured).
HEXAPOD_FK_INFINITY_TOL = 1e-12

#: 1.  An end point whose Study parameters (scaled to e.e = 1) have |Im| below this times their
#: size is tried as a real pose (the real polish decides).
HEXAPOD_FK_REAL_TRY_TOL = 1e-5

#: 1.  Two end points closer than this (relative, on the normalised Study parameters) are one
#: solution: two regular paths ending there mean a path jumped, and the platform is retracked.
HEXAPOD_FK_DISTINCT_TOL = 1e-7

#: 1.  An end point whose Jacobian has reciprocal condition below this is a singular (multiple)
#: solution, its realness and multiplicity uncertain.
HEXAPOD_FK_SINGULAR_RCOND = 1e-10

#: Newton iterations of the real polish of a forward solution (six leg equations, pose chart).
HEXAPOD_FK_POLISH_ITER = 8

#: retracks with another gamma when a path fails or jumps, before the platform is flagged.
HEXAPOD_FK_RETRIES = 3

# --- the compiled sigma_min (modules/hexapod/_kernels/track.py) and arm IK (modules/hexapod/_arm_ik) ---

#: 1.  The compiled sigma_min takes the smallest eigenvalue of the Gram matrix Js^T Js (Householder
#: tridiagonal, Laguerre from below) where trace(Js^T Js) / sigma_min**2 is at most this, the
#: one-sided Jacobi SVD above: the Gram route's rounding is ~6 eps trace / sigma_min (absolute),
#: <= 1e-14 here (tests/test_hexapod_module.py: 1e-13 from numpy's SVD).
HEXAPOD_GRAM_RATIO_MAX = 1e3

#: 1 (times eps trace G).  The near-singularity flag of the compiled tracking
#: (:func:`shrm.modules.hexapod._kernels.sigma._above`) calls sigma_min surely above sing_tol
#: where the Cholesky factorisation of G - (sing_tol**2 + this eps trace G) I succeeds, G = Js^T Js.
#: The shift exceeds the rounding of forming G (|dG| <= gamma_6 |Js|^T |Js|, 2-norm <= gamma_6
#: trace G, and ~3 eps for the column scaling) plus that of the factorisation (Higham, Thm 10.3:
#: |dH| <= gamma_7 |L||L^T|, 2-norm <= gamma_7 trace H): ~16 eps trace G in all.  With 256,
#: lambda_min(G) >= sing_tol**2 + 240 eps trace G, so sigma_min - sing_tol >= 120 eps trace G /
#: sigma_min >= 120 eps |Js|_2: more than the rounding of an SVD (~eps |Js|_2), whose flag is then
#: the same.  Elsewhere (sigma_min within ~sqrt(256 eps trace G) ~ 4e-7 of sing_tol, or below)
#: the kernel's sigma_min decides (docs/hexapod-fk.md, "Tracking and the near-singularity flag").
HEXAPOD_SIGMA_SHIFT_EPS = 256.0

#: Laguerre steps of the Gram route before it gives up (to the SVD): from 0 a near-double
#: smallest eigenvalue (the semi-regular design) takes about 7 (cubic once inside the pair).
HEXAPOD_LAGUERRE_MAX_STEPS = 24

#: 1.  The Laguerre iteration stops once the pivots' signs bracket the eigenvalue in [x, x (1 +
#: this)] (sigma_min to half of it: ~5e-14 relative, above the Gram route's rounding of
#: ~6 eps trace / lambda).
HEXAPOD_LAGUERRE_STEP_TOL = 1e-13

#: 1.  ... probed once a plain Laguerre step is below this relative to x (cubic convergence: the
#: next point is then within ~this**3 of the eigenvalue).
HEXAPOD_LAGUERRE_PROBE = 1e-5
