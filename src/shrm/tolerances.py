"""Every general threshold of shrm, named once, with its unit and the reason for its value.
The thresholds of one module type's own algorithms are in its folder, in
``shrm/modules/<type>/tolerances.py``, with the same conventions.

Both engines import these names (the compiled kernels freeze them as constants when they are
compiled), so a threshold cannot differ between the numpy and the compiled path.  The ones a
user may tune are also keyword arguments of the public functions, whose defaults are the
``*_DEFAULT`` names here; the others are properties of the algorithms.

Units: "m" is metres; "1" is a pure number; "Z/L and rad" is a pose distance whose length
part is divided by the module's size L (its :attr:`~shrm.modules.base.ModuleType.size`, so it
is a pure number) and whose angle parts are radians (the type's
:meth:`~shrm.modules.base.ModuleType.pose_distance`).  Where a rule needs an absolute length,
the module's size L is floored at LENGTH_FLOOR (a length, m), never compared with a pure
number.
"""

# --------------------------------------------------------------------------- lengths
#: m.  Some absolute stopping rules use max(L, LENGTH_FLOOR) as the module's length scale, so
#: that tiny modules keep the stopping rule of a 1 m module (the rules were tuned on modules of
#: 0.3-2 m).  A length, compared with lengths only.
LENGTH_FLOOR = 1.0

#: m.  Modules whose base circumradius L lies in [UNIT_BAND_LOW, UNIT_BAND_HIGH] are solved as
#: given; any other module is solved as its copy scaled by a power of two 2**-k that puts L in
#: [0.5, 1) m (exact in binary floating point), and its lengths are scaled back
#: (the type's :meth:`~shrm.modules.base.ModuleType.length_unit`).  The band is the range the numerical rules were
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
#: Z/L and rad.  Candidates closer than this are one mode.
DEDUPE_TOL_DEFAULT = 1e-7
#: 1.  Newton iteration cap of the polish.
POLISH_MAX_ITER_DEFAULT = 30
#: 1 (|Z_a - Z_b| / L).  Two tried roots closer than this send the module down the careful path
#: (a multiple root: its candidates may polish to fewer or more modes than roots).
CLOSE_ROOTS = 1e-3

# --------------------------------------------------------------------------- roots of the polynomial (compiled Aberth)

# --------------------------------------------------------------------------- Newton on the leg equations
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
#: the entries' unit (m, or rad).  Below this largest magnitude the squares of a 3-vector's
#: entries and their sum are finite (3e300 at most), so its norm is the plain sqrt of the sum;
#: from it on, the norm is taken of the vector scaled by its largest entry (no overflow, so no
#: RuntimeWarning from numpy).
NORM3_SQUARE_MAX = 1e150
#: 1 and 1 (relative).  sigma_min of a 3x3 matrix: Newton on its characteristic cubic stops
#: after SIGMA_MIN_MAX_ITER steps or a step below SIGMA_MIN_STEP_TOL times the iterate.
SIGMA_MIN_MAX_ITER = 200
SIGMA_MIN_STEP_TOL = 1e-16
#: 1 (relative).  A compiled continuation's regularity test passes without the exact sigma_min
#: when the certified lower bound |det| / sqrt(m) (where the sigma_min cubic's climb starts;
#: a kernel's _sigma_min_above) is at least the tolerance times 1 + SIGMA_MIN_BOUND_MARGIN: a
#: margin far above rounding (a few 1e-16), far below the bound's slack on the steps of a path
#: (sigma_min ~0.1 against a tolerance of 1e-6).
SIGMA_MIN_BOUND_MARGIN = 1e-8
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
#: m (in the module's own units, scaled by its length unit).  The corrector's residual bound is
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

# --------------------------------------------------------------------------- sweep: the tables of working modes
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
#: 1.  Bisections of one interval of a path with a scene at most (:func:`shrm.arm.path.scene_path`):
#: an interval whose clearance is not certified after them (2**6 = 64 sub-intervals) is reported
#: "not_certified" (docs/redundancy.md, "Paths with a scene").
PATH_SUBDIVISION_DEPTH = 6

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

# --------------------------------------------------------------------------- dynamics (shrm.dynamics)
#: 1 (relative to the trace).  An inertia tensor (kg m^2) is symmetric and its principal
#: moments obey the triangle inequality to this share of their sum: rounding of a tensor
#: written in decimals, or rotated, leaves ~1e-16; a typing error leaves far more.
INERTIA_TRIANGLE_TOL = 1e-12

# ------------------------------------------------------ forward dynamics (shrm.dynamics.forward)
#: m.  The Newton tolerance of the legs' FK at every evaluation of the forward dynamics (the
#: types' fk_track): the poses are the legs' FK to rounding (~1e-15 m at 1 m legs).
FORWARD_FK_TOL = 1e-13
#: m.  The largest closure residual max |ik(pose) - legs| the forward dynamics accepts: above
#: it the FK failed (a singular pose) and the integration stops with one ShrmError line.
FORWARD_CLOSURE_MAX = 1e-12

# ------------------------------------------- timing under force limits (shrm.arm.path.optimal_timing)
#: 1 (relative to the limit).  A leg force or rate of the fastest timing may exceed its limit by
#: this share: toppra's LPs (seidel) solve to ~1e-9 relative, its s_dot = sqrt(x) rounds.
TIMING_LIMIT_TOL = 1e-6

# --------------------------------------------------------------------------- scenes and redundancy
#: 1.  Golden-section iterations of the distance from a leg's segment to a convex obstacle
#: (:mod:`shrm.scene.golden`): the bracket shrinks to 0.618**48 ~ 1e-10 of the segment, so the
#: reported clearance (a lower bound: the bracket times the length is taken off) is within
#: ~1e-10 m per m of segment of the true one.
SCENE_GOLDEN_ITER = 48
#: m.  Pairs whose bounding-sphere distance exceeds the margin by more than this are not
#: computed exactly (their bound is reported): a step of the redundancy solver moves no body
#: point by more than REDUNDANCY_STEP_MAX times a module's size, far less than this.
SCENE_CULL_DISTANCE = 0.5
#: 1 (times the module's size L).  The largest leg change of one null-space step of
#: :func:`shrm.arm.redundancy.arm_ik_redundant` (before its line search).
REDUNDANCY_STEP_MAX = 0.05
#: 1.  Null-space steps of arm_ik_redundant (default ``max_iter``).
REDUNDANCY_MAX_ITER_DEFAULT = 40
#: 1.  Step halvings of arm_ik_redundant's line search.
REDUNDANCY_HALVINGS = 6
#: 1 (relative).  arm_ik_redundant stops when a step improves the weighted objective by less
#: than this share of its value.
REDUNDANCY_REL_IMPROVEMENT = 1e-6
#: 1 (relative).  The fast route (``method="fast"``) stops when a step improves the weighted
#: objective by less than this share of its value.  Its Gauss-Newton steps converge linearly
#: (the objectives keep a residual at their optimum): the objective then ends within a median
#: 1.4e-6 (n = 4) and 2.3e-5 (n = 10) relative of where 1e-6 ends it, 7.4e-4 at most, in 3 and
#: 6 steps instead of 5 and 10 (150 targets each: docs/redundancy.md "Speed").
REDUNDANCY_FAST_REL_IMPROVEMENT = 1e-4
#: m.  The clearance constraints of a null-space step are linear: the step asks for this much
#: above the margin so that the curvature of the true distance does not put the re-projected
#: pose below it (every accepted pose is still checked against the margin itself).
REDUNDANCY_CLEARANCE_SLACK = 1e-6
#: 1.  Golden-section iterations of each level of the nested search over a platform's disc
#: (:func:`shrm.scene.golden.disc_min`, a disc against a box): brackets of 0.618**18 ~ 1.7e-4 of
#: the diameter, so the reported clearance is a lower bound within ~1.4e-3 m per m of radius (its
#: slack, taken off: conservative); other obstacles have closed forms or a 1-D search.
SCENE_DISC_GOLDEN_ITER = 18
#: 1.  arm_ik_redundant's line search weighs objectives of priority level l by this to the power
#: l (level 0 first): a later level's progress never pays for a visible loss in an earlier one.
REDUNDANCY_PRIORITY_RATIO = 1e-3
#: m.  The floor of a norm divided by in the scene's distances and normals (a zero vector stays
#: zero): no length a scene holds is this small.
SCENE_NORM_FLOOR = 1e-300
#: m per m of module size (rad for angles).  The central-difference step of the objectives' pose
#: derivatives (:mod:`shrm.arm.redundancy.objectives`): their error ~1e-12 relative.
REDUNDANCY_FD_STEP = 1e-6
#: 1.  SLSQP's ftol of the null-space QP (:func:`shrm.arm.redundancy.step.qp_step`): the step is
#: a distance of m^2 ~ 1e-4; this is rounding.
REDUNDANCY_QP_FTOL = 1e-14
#: 1 (times the mean module size, m).  The fast route (:mod:`shrm.arm.redundancy.fast`) puts a
#: pair's clearance into its QP (a velocity damper, Faverjon & Tournassoud 1987) once it is
#: below the margin plus this distance; farther pairs cannot reach the margin in one step.
REDUNDANCY_INFLUENCE = 0.2
#: 1.  The damper's gain: a pair at clearance d may approach the margin by this share of
#: d - margin per step (1 would trust the linearisation fully; below 1 leaves room for its
#: curvature).
REDUNDANCY_DAMPER_GAIN = 0.5
#: 1.  Hildreth sweeps of the fast route's QP at most, and the stop: the largest multiplier change
#: times its row's norm (m, or rad in scaled coordinates) below REDUNDANCY_QP_SWEEP_TOL.
REDUNDANCY_QP_SWEEPS = 300
REDUNDANCY_QP_SWEEP_TOL = 1e-13
#: 1.  Newton steps of the fast route's re-projection onto the task at most (each quadratic:
#: from a null-space step's ~1e-4 m drift, 3 reach rounding).
REDUNDANCY_NEWTON_MAX = 8
#: 1 (relative to arm_ik's tolerances).  The re-projection stops once the end is this share of
#: the tolerances from the target (so the result is well inside them).
REDUNDANCY_NEWTON_SHARE = 1e-3
#: 1.  Golden-section iterations of the compiled distances (:mod:`shrm.arm.redundancy._kernels`):
#: along a segment 0.618**40 ~ 4e-9 of its length (a lower bound within ~1.3e-9 m on a 0.3 m
#: leg); over a disc, per level 0.618**30 ~ 5e-7 of its diameter (a lower bound within ~9e-6 m
#: per m of radius).  Lower bounds: a coarser one only asks for more clearance.
SCENE_FAST_GOLDEN_ITER = 40
SCENE_FAST_DISC_GOLDEN_ITER = 30
#: 1.  A module's pose is refused by the fast route when the determinant of its scaled leg
#: Jacobian d r / d pose changes sign from the plain solution's or its magnitude falls below
#: this share of it (the path then nears a singularity, where the branch could change).
REDUNDANCY_DET_SHARE = 1e-3
#: 1 (relative).  The fast route's QP counts a singular value of the task Jacobian below this
#: share of the largest as zero (its null space), and adds this share of the mean diagonal to
#: each module's Gauss-Newton block (positive definite at rounding).
REDUNDANCY_RANK_TOL = 1e-12
#: 1.  The weight of the shortfalls below the margin in the QP of the closest-clear-pose search
#: (:mod:`shrm.arm.redundancy.closest`) while some clearance is below it, against the end error
#: (both per module size): clearing comes first, the end stays as near the target as it allows.
REDUNDANCY_CLOSEST_CLEAR_WEIGHT = 1e3
#: m per m of module size.  A pose tracked to legs clipped to their strokes gives back legs (its
#: type's IK) within rounding of them: the closest-clear-pose search accepts legs this far
#: outside a stroke and reports them clipped.
REDUNDANCY_CLOSEST_STROKE_ROUND = 1e-12

#: 1.  The exponent of the p-norm the objective "leg_force" lowers (a smooth stand-in for the
#: largest |leg force|, :mod:`shrm.arm.redundancy.objectives_statics`): between the max and
#: count**(1/p) times it (12 legs: 1.17), the second largest leg weighs (f2/f1)**(p-1) of the first.
REDUNDANCY_LEG_FORCE_PNORM = 16.0

# ---------------------------------------------------------------- follow-the-leader (shrm.arm.follow)
#: m per m of module size.  Default bound of the distance of every platform centre o_i from the
#: leader curve (:func:`shrm.arm.follow.follow_the_leader`): a step whose fit leaves a centre
#: farther is reported (status "deviation", with its step and module).
FOLLOW_POSITION_TOL_DEFAULT = 1e-3
#: rad.  Default bound of the angle between a platform's z axis and the curve's tangent at its
#: station.  A module whose centre moves along its base's z axis (the paper's type) points along
#: the chord to the next centre, half the chord's turn off the tangent: 0.15 rad allows a bend of
#: about 0.3 rad per module.
FOLLOW_ANGLE_TOL_DEFAULT = 0.15
#: 1 (per rad, against 1 per module size of the positions).  Weight of the tangent residual
#: (z_i x t) in the follow-the-leader fit: small, so the centres sit on the curve and the
#: frames turn with it as far as the module allows.
FOLLOW_TANGENT_WEIGHT = 0.01
#: 1 (per module size).  Weight of a leg's excess over its stroke (less FOLLOW_STROKE_INSET) in the
#: fit: a stiff one-sided penalty; the result's legs are checked against the strokes themselves.
FOLLOW_STROKE_WEIGHT = 1e3
#: m per m of module size.  The fit keeps the legs this far inside their strokes.
FOLLOW_STROKE_INSET = 1e-6
#: m per m of module size (rad for angles).  Forward-difference step of the fit's Jacobian
#: (error ~1e-7 relative: the Gauss-Newton steps still converge to FOLLOW_STEP_TOL).
FOLLOW_FD_STEP = 1e-7
#: m per m of module size (rad for angles).  The fit stops when its Gauss-Newton step is below
#: this in every pose coordinate (the deviations are measured at the pose reached, not predicted).
FOLLOW_STEP_TOL = 1e-7
#: 1.  Gauss-Newton iterations of one follow-the-leader step (default ``max_iter``).
FOLLOW_MAX_ITER_DEFAULT = 30
#: m.  A tip path whose first point is nearer the base origin o_0 than this starts there; else
#: the curve is the straight segment from o_0 to it, then the path.
FOLLOW_BASE_GAP = 1e-9
#: 1 (relative).  Levenberg damping of the fit's normal equations: the diagonal times 1 + this
#: (rounding insurance, not a regularisation).
FOLLOW_DAMPING = 1e-12
#: 1 (relative).  The fit's normal equations' diagonal (after FOLLOW_DAMPING) is raised to at
#: least this times its largest entry: a coordinate that the residual does not see (a six-leg
#: platform's turn about its own z axis at a pose parallel to its base, where nothing of the fit
#: moves) then takes no step, where it made the equations singular.
FOLLOW_NULL_FLOOR = 1e-12
#: m per m of module size.  The legs the fit reads off the joint centres of ``legs_layout()`` and
#: the type's IK of the fitted poses agree to this (rounding); more means the type's legs are not
#: its joint-centre distances, and follow-the-leader refuses it.
FOLLOW_LEG_AGREEMENT = 1e-9
#: 1 (relative).  An insertion arc length may pass the curve's length by this share (rounding of a
#: caller's own sum).
FOLLOW_INSERTION_ROUNDING = 1e-12
