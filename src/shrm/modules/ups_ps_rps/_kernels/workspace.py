"""The scratch space of the mode kernels, declared once: every slot by name and length.

The kernels work in a few flat arrays allocated once per batch (floats, ints, booleans for the
modes of one module; floats and ints for the careful path).  Each slot below is declared with
its length; its offsets (``NAME``, ``NAME_END``) are computed here, in declaration order, and
the totals (``MODE_FLOATS`` ...) are the arrays' sizes.  numba freezes these module constants
when it compiles the kernels, so a slot is a constant slice, as fast as a literal one, and no
offset is ever typed by hand.  Slots never overlap (no aliasing between stages).

Imported only when numba is installed (extra ``fast``).
"""
class Layout:
    """Offsets of consecutive slots in one flat array."""

    def __init__(self):
        self.size = 0

    def slot(self, length):
        """Declare the next slot of ``length`` entries: returns its (start, end) offsets."""
        start = self.size
        self.size += int(length)
        return start, self.size


#: roots of one module: 12 in w give 24 in Z (slot u and u + 12 are mirrors)
N_W = 12
N_Z = 24
#: candidates of one module: six (two beta, three lambda each) for each of up to 12 jobs (the
#: row length of the candidate work rows)
CV = 6 * N_W
#: candidate poses of the careful path: the modes kept (up to 24) plus six candidates and their
#: mirrors for each of up to 12 suspect roots
NC_MAX = N_Z + 12 * N_W

# ----------------------------------------------------------------- modes of one module: floats
_F = Layout()
ZR, ZR_END = _F.slot(N_Z)              # Re Z of the 24 roots, unsorted (m)
ZI, ZI_END = _F.slot(N_Z)              # Im Z (m)
X, X_END = _F.slot(3)                  # Newton iterate (Z, beta, lambda)
CS, CS_END = _F.slot(4)                # its (cos beta, sin beta, cos lambda, sin lambda)
JAC, JAC_END = _F.slot(9)              # 3x3 Jacobian, row-major
FX, FX_END = _F.slot(3)                # Newton residual vector
DX, DX_END = _F.slot(3)                # Newton step
JOB_Z, JOB_Z_END = _F.slot(N_W)        # Z of each polish job (m)
JOB_CS, JOB_CS_END = _F.slot(4 * N_W)  # rows of 12: cos beta, sin beta, cos lambda, sin lambda
JOB_X, JOB_X_END = _F.slot(3 * N_W)    # rows of 12: Z, beta, lambda
JOB_RES, JOB_RES_END = _F.slot(N_W)    # leg residual of each job's result (m)
JOB_DONE, JOB_DONE_END = _F.slot(N_W)  # 1.0 where the first Newton step ended the job
CAND_Z, CAND_Z_END = _F.slot(CV)       # Z of the candidates (6 per job)
CAND_V, CAND_V_END = _F.slot(5 * CV)   # rows of CV: cos beta, sin beta, cos lambda, sin lambda, residual
MODE_FLOATS = _F.size

# ----------------------------------------------------------------- modes of one module: ints
_I = Layout()
ORDER, ORDER_END = _I.slot(N_Z)  # order[s]: the unsorted slot of sorted root s
POS, POS_END = _I.slot(N_Z)            # pos[u]: the sorted place of unsorted slot u
SORT_A, SORT_A_END = _I.slot(N_W)      # the 12 roots +z in sorted order
SORT_B, SORT_B_END = _I.slot(N_W)      # their mirrors -z in sorted order
VALID_LIST, VALID_LIST_END = _I.slot(N_Z)  # sorted slots holding a mode
TRIED_LIST, TRIED_LIST_END = _I.slot(N_Z)  # sorted slots whose candidates were tried
JOB_OF, JOB_OF_END = _I.slot(N_W)      # polish job of each w-root (-1: none)
MODE_INTS = _I.size

# ----------------------------------------------------------------- modes of one module: booleans
_B = Layout()
PAIRED, PAIRED_END = _B.slot(N_W)      # conjugate pairing of the roots in w
NONREAL, NONREAL_END = _B.slot(N_Z)    # sort key: root counted as non-real
NEAR, NEAR_END = _B.slot(N_Z)          # near-real root (tried, a failure is an alarm)
LOOSE, LOOSE_END = _B.slot(N_Z)        # loose root (tried, a failure is no alarm)
PARTNER, PARTNER_END = _B.slot(N_Z)    # the other root of a loose pair (tried if the first gave a mode)
SUSPECT, SUSPECT_END = _B.slot(N_W)    # w-root whose candidates the careful path polishes
TRIED, TRIED_END = _B.slot(N_Z)        # roots whose candidates were tried (near, loose, mirrors)
JOB_NEAR, JOB_NEAR_END = _B.slot(N_W)  # the job's root is near-real
MODE_BOOLS = _B.size

# ----------------------------------------------------------------- careful path: floats
_CF = Layout()
C_CAND, C_CAND_END = _CF.slot(3 * NC_MAX)    # candidate poses (nc, 3)
C_RES, C_RES_END = _CF.slot(NC_MAX)          # their residuals; later the modes' slot distances
C_MODES, C_MODES_END = _CF.slot(3 * NC_MAX)  # distinct modes kept (m, 3)
C_MRES, C_MRES_END = _CF.slot(NC_MAX)        # their residuals (m)
C_X, C_X_END = _CF.slot(3)
C_CS, C_CS_END = _CF.slot(4)
C_JAC, C_JAC_END = _CF.slot(9)
C_FX, C_FX_END = _CF.slot(3)
C_DX, C_DX_END = _CF.slot(3)
C_CAND_Z, C_CAND_Z_END = _CF.slot(CV)
C_CAND_V, C_CAND_V_END = _CF.slot(5 * CV)
CAREFUL_FLOATS = _CF.size

# ----------------------------------------------------------------- careful path: ints
_CI = Layout()
C_RANK, C_RANK_END = _CI.slot(NC_MAX)  # candidates by residual
C_BEST, C_BEST_END = _CI.slot(NC_MAX)  # nearest free slot of each mode (-1 unknown, -2 placed)
C_SEEN, C_SEEN_END = _CI.slot(N_W)     # roots whose candidates were added
CAREFUL_INTS = _CI.size
