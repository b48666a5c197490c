"""Named tolerances of the 3-RPS module type, with their units (the general ones and the
conventions of units are in :mod:`shrm.tolerances`)."""

#: m.  The largest L, l or leg of a 3-RPS module (checked before any arithmetic by
#: :func:`shrm.modules.rps3.checks.check_module_input`, with the other types' proportions check,
#: :func:`shrm.modules.proportions.check_proportions`): the poses' residuals are computed in
#: metres from squared lengths, which overflow near 1e154 m; 2**300 m (~2e90) leaves room, as
#: HEXAPOD_LENGTH_MAX does for the hexapod (l = 1e300 m gave a numpy overflow RuntimeWarning
#: and then a LinAlgError).
RPS3_LENGTH_MAX = 2.0 ** 300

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

#: 1 (w = tan^2(theta_1/2)).  A 3-RPS module whose univariate p(w) has a root with Re w above
#: this (theta_1 within 2 atan(1/64) = 1.8 deg of pi) is solved again from coefficients taken on
#: wider circles (:data:`.polynomial.RADII_WIDE`), its modes those of the solve with more modes
#: (:mod:`shrm.modules.rps3.fk_all`): 4096 = 64^2 is the largest circle of RADII in w, beyond
#: which the top coefficients' rounding, M(rho)/rho^(2k), is no longer bounded by the roots'
#: size (two legs 2^-20 m above L + l = 2 m: c8 off by 22 %, the two modes' real roots w ~ 8.4e6
#: a complex pair, 0 modes of the certified 4).  127 of 8000 random modules have such a root.
RPS3_FAR_ROOT = 4096.0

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

#: 1.  Three or more roots w of the 3-RPS univariate within this max(|w|, 1) of each other are
#: one cluster, as two within CLOSE_ROOTS are (:mod:`shrm.modules.rps3.fk_all`): each of its
#: roots tries every pair (theta_2, theta_3) and an extra mode takes a free slot of the cluster.
#: Three equal legs give triple roots, each with three modes sharing theta_1, and a triple root
#: comes out spread by ~(cond eps)^(1/3): up to 3e-3 (equal legs, L 0.3..5 m, l/L 0.3..1.7, r up
#: to 3 max(L, l)), ~1e-2 from the compiled engine's Aberth at l/L >= 1.7; a simple root caught
#: in a cluster costs candidates only.  At 5e-2 the stalled candidates of such extra tries began
#: to flag counts of random modules uncertain (1 of 8000), at 2e-2 none.
RPS3_TRIPLE_ROOT_SPREAD = 2e-2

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

#: 1.  Equal steps of the 3-RPS working-mode continuation from the home pose
#: (:mod:`shrm.modules.rps3.continuation`, compiled in :mod:`shrm.modules.rps3._arm_ik.branch`):
#: its second-order predictor and the det-sign guard keep it on the branch that 1024 steps
#: follow (benchmarks/rps3_continuation.py: 0 disagreements on 10 000 random and 500
#: near-fold targets), at a quarter of the former 64 steps' cost.
RPS3_CONTINUATION_STEPS = 16

#: 1.  Halvings of a grid interval of the 3-RPS continuation whose one step fails (its 2**k
#: equal substeps, from the interval's start again): 6 brings the step to the 1024 equal steps
#: of the reference near a fold, where the pose moves fast.
RPS3_CONTINUATION_MAX_HALVINGS = 6

#: rad.  A Newton step in the 3-RPS kernel's leg angles of at most this turns their cosines and
#: sines by angle sums with cos d = 1 - d^2/2, sin d = d - d^3/6 (error d^4/24 ~ 4e-18, below
#: rounding) instead of going through the angles (atan2, cos, sin).
RPS3_THETA_TURN_STEP = 1e-4

#: 1.  The compiled 3-RPS sweep takes cond of the leg-to-end Jacobian from its Gram matrix
#: (:mod:`shrm.modules.rps3._sweep.cond`) up to this, whose rounding (~6 eps cond**2 relative,
#: 1.3e-11 at 100) stays 10 times inside the sweep's agreement with the SVD (1e-10); above it,
#: and near the SINGULAR_JACOBIAN bound, the SVD decides.
RPS3_SWEEP_GRAM_COND_MAX = 100.0

#: Newton steps, at most, on the Gram matrix's characteristic polynomial for each end of its
#: spectrum (monotone, quadratic once near; an unsettled one hands the sample to the SVD).
RPS3_SWEEP_GRAM_NEWTON_MAX = 60

#: 1 (relative).  That Newton ends after a step below this (16 eps: below it the polynomial's
#: rounding moves the iterate, ~1 ulp a step; the convergence being quadratic, or at worst
#: linear with ratio 1/2 at a double root, the root is then exact to a few eps).
RPS3_SWEEP_GRAM_ROOT_STEP = 16 * 2.0**-52
