"""Named tolerances of the 2-UPS/PS+RPS module type, with their units (the general ones and the
conventions of units are in :mod:`shrm.tolerances`)."""

#: 1 (|Im Z| / max(|Z|, L)).  Roots this close to the real axis are tried as real: rounding
#: moves near-double real roots off the axis by about sqrt(eps).
IMAG_TOL_DEFAULT = 1e-4

#: 1 (|Im Z| / max(|Z|, L)).  One root of each conjugate pair up to this is tried too: a tight
#: cluster of real roots can come out of the root finder as complex pairs (tests/test_batch_clusters.py).
LOOSE_IMAG_TOL_DEFAULT = 1e-3

#: 1 (in units of |Im Z|).  The mode polished from such a loose root counts only when its Z lies
#: within LOOSE_REACH |Im Z| of Re Z: a cluster's real modes lie 0.01-0.7 |Im Z| away, while
#: Newton from a genuinely complex root goes to another root's mode 0.1-1 max(|Z|, L) away.
LOOSE_REACH_DEFAULT = 10.0

#: 1 (times the dedupe distance).  Two slots whose modes are closer than DUPLICATE_FACTOR times
#: the dedupe distance send the module down the careful path (they may be one mode twice).
DUPLICATE_FACTOR = 1e3

#: 1 (|Im Z| / max(|Z|, L)).  The sort of the 24 roots puts those with |Im Z| above this after
#: the real ones (display order only; which roots are tried is IMAG_TOL's business).
SORT_IMAG_TOL = 1e-6

#: m.  Root real parts below this are set to +0 (a canonical sign for pure-imaginary roots).
ROOT_ZERO_FLUSH = 1e-300

#: 1 (|Z_a - Z_b| / max(|Z_a|, L), and |Im Z| / max(|Z|, L)).  The count of real modes is
#: *uncertain* (``count_certain`` False) when a root within COUNT_MARGIN of the real axis has
#: another root within 2 COUNT_MARGIN (a near-double real root, or a near-real complex pair), or
#: when a root farther from the axis still polished to a mode.
#: There the real/complex decision rests on differences below what the float coefficients
#: resolve (a double root moves by about sqrt(eps cond), and near-singular modules have
#: near-double roots 1e-9 .. 1e-5 apart, tests/oracle/README.md), so a float solver may count
#: two modes too many or too few; the modes of such roots are flagged ``near_singular``.
#: Checked against the exact oracle on 950 modules (tests/test_oracle_agreement.py).
COUNT_MARGIN = 1e-4

#: 1.  Sweeps of the Aberth-Ehrlich iteration per module before the companion eigenvalues
#: take over (about 8 sweeps is typical).
ABERTH_MAX_SWEEPS = 200

#: 1.  A root is final when |p(z)| <= ABERTH_RESIDUAL_FACTOR eps sum_i |a_i| |z|**i (it cannot
#: be improved in double precision) ...
ABERTH_RESIDUAL_FACTOR = 8.0

#: 1 (a squared ratio).  ... or when its Aberth correction c satisfies |c|**2 <=
#: ABERTH_FINAL_STEP2 |z|**2, i.e. |c| <= 1e-7 |z| (the iteration converges cubically near
#: simple roots, so the corrected value is then exact to rounding).  Given as the square
#: because the test compares squares, and (1e-7)**2 is not the double 1e-14.
ABERTH_FINAL_STEP2 = 1e-14

#: 1.  Newton stops when |dZ| <= STEP_TOL max(L, LENGTH_FLOOR) and every angle step is at most
#: STEP_TOL * ANGLE_STEP_FACTOR rad: below that a step changes nothing in double precision.
STEP_TOL = 1e-15

#: rad per unit of STEP_TOL (see STEP_TOL).
ANGLE_STEP_FACTOR = 10.0

#: 1 (in L) and rad.  A Newton step is scaled down so that |dZ| <= STEP_CAP_Z L and every angle
#: step is at most STEP_CAP_ANGLE rad: keeps Newton where the leg equations are near quadratic.
STEP_CAP_Z = 0.5

STEP_CAP_ANGLE = 0.5

#: Z/L and rad, and 1.  A step below ROUNDING_FLOOR_STEP that is not smaller than
#: ROUNDING_FLOOR_RATIO times the one before is rounding noise: Newton stops (not applied).
ROUNDING_FLOOR_STEP = 1e-11

ROUNDING_FLOOR_RATIO = 0.25

#: Z/L and rad, and 1 (times max(L, LENGTH_FLOOR)).  Right after a step below
#: QUADRATIC_STOP_STEP, Newton stops when the residual is below QUADRATIC_STOP_RESIDUAL
#: max(L, LENGTH_FLOOR): quadratic convergence puts the next step at the rounding level.
QUADRATIC_STOP_STEP = 1e-9

QUADRATIC_STOP_RESIDUAL = 1e-12

#: 1, Z/L and rad, 1.  The extra tries of the careful path give up after PATIENCE steps in a
#: row above PATIENCE_MIN_STEP that are not shorter than PATIENCE_SHRINK times the one before
#: (Newton is not in the basin of a solution; those failures cost most of the careful path).
PATIENCE = 4

PATIENCE_MIN_STEP = 1e-8

PATIENCE_SHRINK = 0.9

#: 1 (times machine epsilon).  The cyclic Jacobi iteration for the eigenvalues of a symmetric 3x3
#: block of the end stiffness skips a rotation whose off-diagonal entry is below this times
#: sqrt(|a_pp a_qq|) eps (it changes no eigenvalue in double precision), and stops after
#: SWEEP_EIG3_MAX_SWEEPS sweeps (it converges quadratically in 3-5).
SWEEP_EIG3_SKIP = 1.0

SWEEP_EIG3_MAX_SWEEPS = 30

#: 1 (|Im w| / |w|).  A float root of the polynomial in w this close to the real axis is tested
#: as real first (a box centred on the real axis); a heuristic only: a wrong guess fails the
#: test and sends the module to flint's rigorous isolation, it never changes what is proven.
CERTIFY_REAL_SEED = 1e-6

#: 1 (times the Newton step bound |p(m)/p'(m)|).  Half-width of the Krawczyk box about a float
#: root: K(X) lies about one step from m, so a few steps leave room for the contraction.
CERTIFY_BOX_FACTOR = 4.0

#: 1 (the mean squared leg (r1**2 + r2**2 + r3**2) / 3 in units of L**2).  Modules above it take
#: the roots near w = (Z/L)**2 ~ p from the FK polynomial in the shifted variable u = w - p + 1 +
#: (l/L)**2 (polynomial.py): in w those roots crowd into a cluster that rounding spreads over
#: about 1 % of Z, and modes are lost from legs of about 6-8 L on (tests/test_ups_long_legs.py).
#: 16 (rms leg 4 L): above every module with legs up to 2.5 m at L >= 0.625 m, whose roots are
#: as before, to the bit.
SHIFT_MIN_MEAN_LEG2 = 16.0

#: 1 (times eps times the longest leg r).  A leg is a double, and the squared legs the residual
#: is computed from round at eps r**2: a polished mode's residual is about eps r (at most
#: 3.5 eps r measured on legs of 10-1e6 L).  module_fk_all's default ``tol`` is raised to this
#: times eps r (rounded up to a power of two) where that exceeds RESIDUAL_TOL_DEFAULT (legs
#: from about 7e3 m in the module's units on), and a given ``tol`` below it is refused there.
#: The continuation's leg residual bound (working_mode.leg_residual_bound: the working mode,
#: its compiled check, follow) is raised to this times eps r, not rounded, where larger.
RESIDUAL_ROUNDING_ULPS = 64.0

#: 1 (times eps (r/L)**2, r the longest leg).  Where an angle moves the legs by only ~ L l / r
#: per radian (beta near +/- pi/2 on long legs), the rounding of the legs leaves it uncertain
#: by ~ eps (r/L)**2 rad: Newton stops at points that far apart for one mode (up to 1.4 eps
#: (r/L)**2 measured).  module_fk_all's ``dedupe_tol`` is raised to this times eps (r/L)**2
#: (rounded up to a power of two) where that exceeds it (legs from about 5e3 L on).
DEDUPE_ROUNDING_FACTOR = 16.0

#: 1 (times eps c, c = p - 1 - (l/L)**2 the shift of the long legs' polynomial in u = (Z/L)**2 - c,
#: in units of L**2).  The count flags of a module with long legs test its roots of the u
#: polynomial in u (count.long_leg_cluster_roots), recomputed from the reported roots Z, whose
#: (Z/L)**2 ~ c rounds at a few eps c: two roots of u closer than this times eps c count as a
#: cluster whatever COUNT_MARGIN says (it binds from legs of ~3e5 L on).
LONG_COUNT_ROUNDING_ULPS = 16.0
