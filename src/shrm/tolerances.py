"""Every threshold of shrm, named once, with its unit and the reason for its value.

Both engines import these names (the compiled kernels freeze them as constants when they are
compiled), so a threshold cannot differ between the numpy and the compiled path.  The ones a
user may tune are also keyword arguments of the public functions, whose defaults are the
``*_DEFAULT`` names here; the others are properties of the algorithms.

Units: "m" is metres; "1" is a pure number; "Z/L and rad" is a pose distance whose Z part is
divided by the module's base circumradius L (so it is a pure number) and whose angle parts
are radians (see :func:`shrm.modules.ups_ps_rps.pose.pose_distance`).  Where a rule needs an
absolute length, the module's size L is floored at LENGTH_FLOOR (a length, m), never
compared with a pure number.
"""

# --------------------------------------------------------------------------- lengths
#: m.  Some absolute stopping rules use max(L, LENGTH_FLOOR) as the module's length scale, so
#: that tiny modules keep the stopping rule of a 1 m module (the rules were tuned on modules of
#: 0.3-2 m).  A length, compared with lengths only.
LENGTH_FLOOR = 1.0

#: m.  Modules whose base circumradius L lies in [UNIT_BAND_LOW, UNIT_BAND_HIGH] are solved as
#: given; any other module is solved as its copy scaled by a power of two 2**-k that puts L in
#: [0.5, 1) m (exact in binary floating point), and its lengths are scaled back
#: (:mod:`shrm.modules.ups_ps_rps.scale`).  The band is the range the numerical rules were
#: tuned on (0.3-2 m), so that results do not depend on the unit of length.
UNIT_BAND_LOW = 0.25
UNIT_BAND_HIGH = 2.0
#: 1.  The platform circumradius l and every leg length must lie within SIZE_RATIO_MAX**-1 ..
#: SIZE_RATIO_MAX times L: the forward-kinematics polynomial holds powers of the lengths up to
#: the 24th, which beyond that ratio leave the double range (and such a module is, to the
#: rounding level, a point or a line).
SIZE_RATIO_MAX = 1e6

# --------------------------------------------------------------------------- all modes (module_fk_all)
#: m.  A mode is reported only when its leg residual max_j |r_j(pose) - r_j| is at most this
#: (``tol`` of module_fk_all, ``--tol`` of the CLI): about 1e4 times the rounding level of
#: legs of 1 m, far below any physical tolerance.  The default for modules in the unit band;
#: a module solved at the scale 2**-k (UNIT_BAND_LOW) gets RESIDUAL_TOL_DEFAULT * 2**k m.
RESIDUAL_TOL_DEFAULT = 1e-10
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
#: Z/L and rad.  Candidates closer than this are one mode.
DEDUPE_TOL_DEFAULT = 1e-7
#: 1.  Newton iteration cap of the polish.
POLISH_MAX_ITER_DEFAULT = 30
#: 1 (times the dedupe distance).  Two slots whose modes are closer than DUPLICATE_FACTOR times
#: the dedupe distance send the module down the careful path (they may be one mode twice).
DUPLICATE_FACTOR = 1e3
#: 1 (|Z_a - Z_b| / L).  Two tried roots closer than this send the module down the careful path
#: (a multiple root: its candidates may polish to fewer or more modes than roots).
CLOSE_ROOTS = 1e-3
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

# --------------------------------------------------------------------------- roots of the polynomial (compiled Aberth)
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

# --------------------------------------------------------------------------- Newton on the leg equations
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
#: rad.  Angle steps below this update (cos, sin) by angle addition with Taylor terms (the
#: first omitted terms are below 3e-21 there); larger ones call cos and sin.
SMALL_ANGLE = 1e-2

# --------------------------------------------------------------------------- small linear algebra
#: 1.  A 3x3 system is solved directly when |det J| > SOLVE3_RCOND max|J_ij|**3, else by the
#: pseudo-inverse (a near-singular Newton step).
SOLVE3_RCOND = 1e-13
#: 1.  Relative cut-off of the singular values in that pseudo-inverse.
PINV_RCOND = 1e-12
#: same unit as max|J_ij|**3.  Floor of the scale in the regularity test (keeps a zero matrix
#: from passing it).
SCALE_FLOOR = 1e-300
#: 1 and 1 (relative).  sigma_min of a 3x3 matrix: Newton on its characteristic cubic stops
#: after SIGMA_MIN_MAX_ITER steps or a step below SIGMA_MIN_STEP_TOL times the iterate.
SIGMA_MIN_MAX_ITER = 200
SIGMA_MIN_STEP_TOL = 1e-16
#: 1.  Sweeps of the one-sided Jacobi SVD (condition numbers); it converges in about 6-10.
JACOBI_MAX_SWEEPS = 60

# --------------------------------------------------------------------------- tracking (module_fk_track)
#: m.  ``converged`` needs the leg residual at most this (scaled like RESIDUAL_TOL_DEFAULT).
TRACK_TOL_DEFAULT = 1e-10
#: 1.  Newton iteration cap of the tracking call.
TRACK_MAX_ITER_DEFAULT = 20
#: Z/L and rad.  A converged pose farther than this from the start may have jumped branch: flagged.
TRACK_MAX_STEP_DEFAULT = 0.2
#: 1 (lengths over L).  ``converged`` needs sigma_min of the scaled leg Jacobian at least this.
TRACK_SING_TOL_DEFAULT = 1e-8

# --------------------------------------------------------------------------- working mode (continuation)
#: 1.  Initial number of equal steps from the home pose to the configured legs.
CONTINUATION_STEPS_DEFAULT = 64
#: 1 (lengths over L).  sigma_min below this along the path is a singularity (branch ambiguous).
CONTINUATION_SING_TOL_DEFAULT = 1e-6
#: 1.  Step halvings allowed in a row before the path is declared singular.
CONTINUATION_MAX_HALVINGS_DEFAULT = 20
#: m (in the module's own units, shrm.modules.ups_ps_rps.scale).  The corrector's residual bound is
#: max(tol, CONTINUATION_RESIDUAL_FLOOR).
CONTINUATION_RESIDUAL_FLOOR = 1e-12
#: Z/L and rad.  A corrector that moved the pose farther than this in one step may have jumped branch.
CONTINUATION_MAX_JUMP = 0.25
#: 1 (path fraction).  A step shorter than this means the path cannot go on.
CONTINUATION_MIN_STEP = 1e-9
#: 1 (path fraction).  A step that would end within this of the next grid point (s = 1, or a
#: frame of the viewer's path) ends on it exactly.
CONTINUATION_END = 1e-15
#: Z/L and rad.  The continued pose must lie this close to one of the modes found by module_fk_all.
MODE_MATCH_TOL_DEFAULT = 1e-6
#: 1.  Newton iterations of one corrector step.
CONTINUATION_CORRECTOR_ITER = 12

# --------------------------------------------------------------------------- sweep: the table of working modes (shrm.modules.ups_ps_rps.sweep_table)
#: 1.  Nodes per leg of a module's table of working modes over its sweep box (nodes^3 continuations
#: from home per distinct module, once per sweep and process: about 1 s per module on one core).
#: The prediction of a sample's pose from its cell (a cubic-accurate blend of the corners' poses
#: and slopes) is then within 1e-5 (Z/L and rad) of the working mode over the paper arm's default
#: box (legs -/+ 20 %), so Newton needs two steps; what a finer table buys is a thinner band of
#: untrusted cells along the singularity surfaces, whose samples are continued from home (the
#: paper arm's default box: 0.15 % of its modules at 9 nodes, 0.08 % at 13, 0.05 % at 17).
SWEEP_TABLE_NODES = 13
#: 1 (lengths over L).  A cell of the table is trusted only when the continuation path of each of
#: its 8 nodes stays at sigma_min >= this (and all 8 end on the same side of the singularity
#: surface, one sign of det J), and a sample is taken from its cell only when sigma_min >= this
#: at its own pose.  Near a fold sigma_min falls like the square root of the distance in leg space
#: (a fold's cell has failing nodes); 0.05 = 5e4 times CONTINUATION_SING_TOL_DEFAULT keeps the
#: table away from where neighbouring paths may part.  Any other sample is continued from home.
SWEEP_TABLE_SIGMA_MIN = 0.05
#: Z/L and rad.  Newton from the cell's prediction must end this close to it (no branch jump): the
#: prediction is within about 1e-4 of the mode, another branch of the same legs lies about
#: 2 sigma_min >= 0.1 away.
SWEEP_TABLE_MAX_JUMP = 1e-2
#: 1.  Newton iteration cap from the prediction (the continuation's corrector budget).
SWEEP_TABLE_NEWTON_ITER = CONTINUATION_CORRECTOR_ITER
#: 1 (times machine epsilon).  The cyclic Jacobi iteration for the eigenvalues of a symmetric 3x3
#: block of the end stiffness skips a rotation whose off-diagonal entry is below this times
#: sqrt(|a_pp a_qq|) eps (it changes no eigenvalue in double precision), and stops after
#: SWEEP_EIG3_MAX_SWEEPS sweeps (it converges quadratically in 3-5).
SWEEP_EIG3_SKIP = 1.0
SWEEP_EIG3_MAX_SWEEPS = 30

# --------------------------------------------------------------------------- whole-arm inverse kinematics (arm_ik)
#: m per m of module size.  arm_ik's default position tolerance: the end point within this
#: times the arm's mean module size L_mean (so 1e-10 m for modules of about 1 m, and the same
#: relative accuracy at any scale); ``tol_position`` (m) overrides it.
IK_POSITION_TOL_DEFAULT = 1e-10
#: 1 (relative).  arm_ik refuses a tol_position below IK_TOL_FLOOR n size (m: n modules of mean
#: size) and a tol_orientation below IK_TOL_FLOOR n (rad): the end pose's rounding grows with
#: the chain (about one ulp per module), and a tolerance below it could never be met (the
#: result would say "unreachable" at a pose that is on the target to rounding).
IK_TOL_FLOOR = 4.4e-16
#: rad.  arm_ik's default orientation tolerance (the angle of R_target R_end^T).
IK_ORIENTATION_TOL_DEFAULT = 1e-9
#: 1.  Iteration cap of arm_ik (accepted steps); Gauss-Newton needs 3-10 on reachable targets.
IK_MAX_ITER_DEFAULT = 100
#: 1 (leg change over the module's L).  No leg changes by more than this times its module's L in
#: one iteration, so that tracking each module from its previous pose stays on its branch.
IK_LEG_STEP_MAX = 0.1
#: 1 (lengths over L).  arm_ik refuses a step that would put a module's sigma_min below this
#: (the continuation's threshold: beyond it the working branch is ambiguous).
IK_SING_TOL_DEFAULT = CONTINUATION_SING_TOL_DEFAULT
#: 1.  Step halvings of arm_ik's line search before the iteration stops.
IK_MAX_HALVINGS = 30
#: 1 (relative to the mean diagonal of J W^-1 J^T).  Levenberg damping of the step: only a
#: regulariser (the step stays Gauss-Newton's minimum-norm step where J has full row rank).
IK_DAMPING = 1e-12
#: 1 (of the half stroke).  While the task error is large, legs farther than this from the middle
#: of their stroke are pulled back in the null space of the task (arm_ik's secondary objective:
#: a solve that runs legs onto their limits can stop at a local minimum there).
IK_LIMIT_MARGIN = 0.5
#: 1.  The pull per iteration, as a fraction of a leg's excess beyond IK_LIMIT_MARGIN.
IK_LIMIT_GAIN = 0.5
#: m per m of mean module size, and rad.  The secondary objective acts only while the position
#: error exceeds this times the mean module size or the angle exceeds this: the last
#: iterations are pure Gauss-Newton, so that the error still falls to the rounding level.
IK_SECONDARY_ERROR = 1e-3
#: 1.  A tracked module's Newton correction (pose distance from the first-order prediction) must be
#: at most this times the predicted move plus IK_CORRECTOR_FLOOR, or the step is refused (halved):
#: a larger correction means the prediction was poor and Newton may have reached another branch.
IK_CORRECTOR_RATIO = 0.5
#: Z/L and rad.  The corrections always allowed (rounding and Newton's own tolerance).
IK_CORRECTOR_FLOOR = 1e-9
#: m or rad (each pose coordinate in its own unit).  The numpy reference of arm_ik predicts a
#: module's pose from d pose / d legs by central differences of the module type's own IK with
#: this step (the prediction only starts Newton and scales the corrector test; the compiled
#: solver has the analytic 3x3 inverse).
IK_PREDICTOR_FD_STEP = 1e-6
#: 1.  Starts arm_ik tries after a solve from the given start stops at a local minimum: the middle
#: of the strokes, then IK_RESTARTS - 1 fixed Halton points over the strokes.
IK_RESTARTS = 4
#: 1 (a fraction of each nominal leg).  An arm without finite strokes restarts from points of
#: the box r (1 -/+ IK_RESTART_SPAN) around its nominal legs r (the paper's modules stay
#: assembled and regular over +/- 15 %: the sweep box of docs/maps.md is +/- 20 %).
IK_RESTART_SPAN = 0.15
#: 1.  A target's rotation part R must satisfy |R^T R - I| <= this and |det R - 1| <= this (a
#: rotation written with 10 or more digits passes; a non-rotation is refused, not projected).
IK_ROTATION_CHECK_TOL = 1e-9
#: 1.  Passes of arm_ik's active-set loop (legs held at a stroke limit leave the step).
IK_ACTIVE_SET_PASSES = 12

# --------------------------------------------------------------------------- velocity and statics
#: 1.  A module Jacobian J_i with 2-norm condition number above this is singular (velocity and
#: statics raise SingularityError): beyond it a solve loses more than 10 of 16 digits.
COND_MAX_DEFAULT = 1e10

# --------------------------------------------------------------------------- paths (shrm.arm.path)
#: Z/L and rad.  A path's module is on the same branch at consecutive samples when its pose,
#: followed (the module type's continuation) from the previous sample's pose along the legs'
#: straight segment to the new legs, lies this close to the IK's pose: both are the same
#: Newton solution to ~1e-12, another branch is 1e-3 or more away.
PATH_BRANCH_TOL = 1e-6
#: m per m of module size.  leg_path's poses must be poses of its legs: each module's legs at
#: its pose (module IK) within this of the legs given (a pose tracked to 1e-10 m passes).
PATH_POSE_RESIDUAL_TOL = 1e-9
#: 1 (relative).  A leg rate |dr/dt| within rate_max (1 + PATH_RATE_TOL) is within its limit:
#: the fastest time scaling puts one leg of every segment exactly at its limit, up to rounding.
PATH_RATE_TOL = 1e-9
#: s.  The duration of a path of an arm without rate limits when none is given: its leg rates
#: are then the legs' derivatives per unit of the path parameter (samples equally spaced in time).
PATH_DURATION_DEFAULT = 1.0
#: m.  The viewer draws a path file on a config's arm only when the module IK of the file's poses
#: gives its legs within this: a path's poses solve its legs to the tracking tolerance (1e-10 m)
#: and the file holds both to 17 digits, while a path of an arm of other sizes L, l is off by
#: millimetres or more.
PATH_FILE_LEG_TOL = 1e-6

# --------------------------------------------------------------------------- reporting
#: 1 (lengths over L).  The tables mark modes whose sigma_min is below this as near-singular.
NEAR_SINGULAR_SIGMA = 1e-6
#: 1 (|Im Z| / max(1, |Z|/m)).  The tables print roots with |Im Z| below this as real.
DISPLAY_REAL_TOL = 1e-9

# --------------------------------------------------------------------------- verification (shrm verify)
#: m and rad.  MuJoCo's platform positions and rotations, and its loop-closure residual, may
#: differ from shrm's by this much (both solve the same equations to ~1e-13).
POSE_TOL_DEFAULT = 1e-9
#: 1 (relative).  End and module twists, MuJoCo against shrm (finite differences of its poses).
TWIST_TOL_DEFAULT = 1e-7
#: 1 (relative).  OpenSees stiffness, deformation and leg/constraint forces against shrm (a
#: frame model with stiff rigid links: its rigid parts are not exactly rigid).
STIFFNESS_TOL_DEFAULT = 1e-4
DEFORMATION_TOL_DEFAULT = 1e-4
FORCE_TOL_DEFAULT = 1e-4
#: m or rad per degree of freedom.  MuJoCo starts from shrm's pose perturbed by this, so that
#: its own solver has to find the closed-loop pose.
PERTURBATION_DEFAULT = 1e-3
#: m.  MuJoCo's settle stops when the loop-closure residual is below this.
CLOSURE_TOL_DEFAULT = 1e-13
#: 1.  Iterations of MuJoCo's settle.
SETTLE_MAX_ITER_DEFAULT = 50
#: 1 (relative).  OpenSees' Newton convergence test (norm of the displacement increment).
OPENSEES_TOL = 1e-14
#: 1.  OpenSees' Newton iteration cap.
OPENSEES_MAX_ITER = 50
#: 1 (max_k |Im x_k| / max(1, max_k |x_k|), x = (Z/L, cos beta, sin beta, cos lambda, sin lambda),
#: all pure numbers).  A finite Bertini solution of the leg system is a real assembly mode when
#: its imaginary parts are at most this, relative to its size.  Bertini refines nonsingular
#: endpoints to its final tolerance (1e-11), so real modes come out with |Im| of 1e-15 .. 2e-13,
#: while the complex solutions of regular modules lie 0.3 or more off the real axis (measured on
#: the paper arm and the random n = 6 arms of tests/test_verify_arms.py): 1e-6 is far from both.  Only near-singular modules (two real modes nearly
#: meeting, shrm's count_certain False) put solutions in between.
BERTINI_IMAG_TOL = 1e-6

# --------------------------------------------------------------------------- pictures
#: m.  The smallest axis span of a 3-D picture (a degenerate point cloud still gets axes).
PLOT_SPAN_FLOOR = 1e-9
#: same unit as the bars.  Added to the top of a bar chart's range so that an all-zero chart
#: still has a non-empty range.
PLOT_RANGE_FLOOR = 1e-300
#: m, N or m/N (whatever a picture draws).  The largest magnitude a picture draws: matplotlib's
#: 3-D projection squares coordinates (axis limits of about 1e154 and more come out infinite),
#: and no arm, load or deflection is anywhere near this size.
PLOT_VALUE_MAX = 1e100


# --------------------------------------------------------------------------- certified modes (certify=True)
#: 1 (|Im w| / |w|).  A float root of the polynomial in w this close to the real axis is tested
#: as real first (a box centred on the real axis); a heuristic only: a wrong guess fails the
#: test and sends the module to flint's rigorous isolation, it never changes what is proven.
CERTIFY_REAL_SEED = 1e-6
#: 1 (times the Newton step bound |p(m)/p'(m)|).  Half-width of the Krawczyk box about a float
#: root: K(X) lies about one step from m, so a few steps leave room for the contraction.
CERTIFY_BOX_FACTOR = 4.0
#: bits.  The working precision of the first attempt of every module (ball arithmetic); it is
#: doubled until everything is decided.
CERTIFY_PREC_START = 64
#: bits.  The working precision at which the certified path gives up with a ShrmError (never
#: reached for finite float input in the tests; a guard against an unforeseen degenerate case).
CERTIFY_PREC_MAX = 4096

# --------------------------------------------------------------------------- workspace volume
#: m.  Default voxel edge of the workspace volume (``shrm plot-map --voxel``,
#: :mod:`shrm.sweep.volume`): 10 cm, about 1/40 of the paper arm's reach (~4 m); at this edge
#: a sweep of 10^4 - 10^5 samples of that arm occupies thousands of voxels (docs/maps.md).
VOXEL_DEFAULT = 0.1
#: 1.  The largest |coordinate / voxel| of a workspace point: voxel indices are int64, and
#: floor(x / voxel) is an exact integer of a double only below 2**53.
VOXEL_INDEX_MAX = 2.0**52
#: m.  The largest voxel edge: its cube times any count of voxels stays in the double range
#: (1e300 cubed does not); ``plot-map --voxel`` takes at most a quarter of it (--convergence
#: draws 4 voxel too).
VOXEL_MAX = 1e100
#: 1.  A field of ``shrm plot-map`` whose values span at most this times their magnitude is
#: drawn as one value: its histogram gets the range value (1 -/+ this) (numpy cannot cut a
#: span of a few ulps into 40 bins).
PLOT_FIELD_SPAN_REL = 1e-9
#: 1.  Thickness of a slab of ``shrm plot-map`` as a fraction of the cloud's extent along the
#: slab's normal: 5 %, thin enough to read as a section, thick enough to hold a few % of the points.
PLOT_SLAB_FRACTION = 0.05
#: 1.  A positive field whose largest / smallest value exceeds this is coloured and binned on a
#: log scale (stiffnesses and condition numbers span decades).
PLOT_LOG_RATIO = 20.0

# --------------------------------------------------------------------------- 3-RPS
#: Z/L and rad.  Newton on a 3-RPS module's leg equations (:mod:`shrm.modules.rps3.polish`)
#: stops once its step is below this (rounding level of poses of size ~1).
RPS3_NEWTON_STEP_TOL = 1e-15
#: 1.  A root w = tan^2(theta_1/2) of the 3-RPS univariate with |Im w| <= this max(|w|, 1) is
#: tried as real (rounding moves a double root off the axis); Newton decides.
RPS3_IMAG_TOL_DEFAULT = 1e-4
#: 1.  Near-real roots up to this (relative) are tried too, a failure there being no alarm (a
#: tight cluster of real roots can come out as a complex pair).
RPS3_LOOSE_IMAG_TOL_DEFAULT = 1e-2
#: 1.  A root t1 = tan(theta_1/2) within this (relative to max(|t1|, 1)) of the real axis and
#: within twice this of another root marks a 3-RPS module's mode count as uncertain.
RPS3_COUNT_MARGIN = 1e-4
#: 1.  A homotopy solution (c_j, s_j) of the 3-RPS polynomial system with every |Im| at most
#: this max(1, |value|) is a real one (:mod:`shrm.modules.rps3.system`).
RPS3_SYSTEM_IMAG_TOL = 1e-8
#: rad.  A proven 3-RPS mode box (leg angles) wider than this is redone at twice the precision
#: (near a fold 64 bits leave ~1e-10), so that the reported floats are accurate to ~1e-13
#: (:mod:`shrm.modules.rps3.certify`); at CERTIFY_PREC_MAX the box is kept as it is.
RPS3_CERTIFY_BOX_RADIUS = 1e-14
#: Z/L and rad.  A 3-RPS mode from the second-best (theta_2, theta_3) pair of a close root
#: (:mod:`shrm.modules.rps3.fk_all`) counts only this far from every other mode: the modes
#: that share theta_1 (two equal legs) lie O(1) apart, while near a fold Newton stalls at
#: points ~1e-6 apart that are one mode.
RPS3_EXTRA_MODE_SEPARATION = 1e-3
#: sweeps.  The Aberth iteration of the 3-RPS kernel's 8 roots w gives up after this many and
#: the companion eigenvalues are taken instead (:mod:`shrm.modules.rps3._kernels.roots`).
RPS3_ABERTH_MAX_SWEEPS = 60
#: 1 (times sum_j |c_j| |w|^j).  A root w of the 3-RPS univariate is final once |p(w)| is below
#: this times the rounding bound of its Horner evaluation (16 eps: p(w) is then rounding noise and
#: a correction would move w at random; a fixed step tolerance stalled there on close roots).
RPS3_ABERTH_FLOOR = 16 * 2.0**-52
#: 1 (relative to |w|).  An Aberth correction below this also makes the root final: the iteration
#: converges cubically, so the corrected root is exact to rounding (as ABERTH_FINAL_STEP2's root).
RPS3_ABERTH_FINAL_STEP = 1e-7
#: rad and Z/L.  Step of the forward differences of the leg lengths in the 3-RPS kernel's final
#: Newton steps in the pose chart (:mod:`shrm.modules.rps3._kernels`): near the chart's edge
#: (beta near pi) the pose from the leg angles reproduces the legs only to ~1e-9.
RPS3_KERNEL_FD_STEP = 1e-7
#: Newton steps in the pose chart, at most, that end the 3-RPS kernel's polish (each only while
#: the leg residual is above a quarter of RPS3_LEG_FLOOR and falls).
RPS3_KERNEL_POSE_STEPS = 6
#: 1 (times the longest leg).  A 3-RPS candidate is a mode only when Newton brings its leg
#: residual max_j |r_j(pose) - r_j| to at most this (~450 eps; the modes reach a few eps): a
#: candidate that stalls above it within ``tol`` is the shadow of a complex pair by a fold (two
#: real modes about to meet), no mode, and it marks the count uncertain.
RPS3_LEG_FLOOR = 1e-13
#: rad.  The 3-RPS kernel's Newton on the sides in the leg angles stops after a step below this
#: that is also below RPS3_THETA_QUADRATIC_RATIO times the step before: it converges
#: quadratically, and what is left the pose polish removes (near a fold it converges linearly
#: and runs on).
RPS3_THETA_QUADRATIC_STEP = 1e-7
#: 1.  See RPS3_THETA_QUADRATIC_STEP.
RPS3_THETA_QUADRATIC_RATIO = 1e-3
#: rad.  A Newton step in the 3-RPS kernel's leg angles of at most this turns their cosines and
#: sines by angle sums with cos d = 1 - d^2/2, sin d = d - d^3/6 (error d^4/24 ~ 4e-18, below
#: rounding) instead of going through the angles (atan2, cos, sin).
RPS3_THETA_TURN_STEP = 1e-4
