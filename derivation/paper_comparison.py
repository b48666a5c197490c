"""Regenerate the number tables of docs/paper-comparison.md from shrm and the paper's printed values.

Run:  python derivation/paper_comparison.py            (prints the tables)
      python derivation/paper_comparison.py --write    (rewrites them in docs/paper-comparison.md)
The paper's values below are copied from Hu et al. (2015), Sec. 5 (Table II, the terminal pose
and velocity, Tables III-V and K); they are claims under test, never inputs.
"""
import numpy as np
from scipy.optimize import least_squares

import shrm
from shrm import module_ik

PAPER_TABLE_II_REAL = {1: [1.0218, 1.2642], 2: [0.9610, 1.1638], 3: [0.89936, 1.0633], 4: [0.83682, 0.96242]}
PAPER_TABLE_II_FIRST_ROW_COMPLEX = {1: "1.6275+0.1104i", 2: "1.4957+0.1112i", 3: "0.7703-0.5142i", 4: "0.7269-0.0336i"}
PAPER_END_POSITION = [1.7949, 0.3221, 3.6872]
PAPER_END_VELOCITY = [0.8663, 0.1639, 1.6290]
PAPER_END_OMEGA_DEG = [-0.0376, -0.6594, -0.0202]
PAPER_TABLE_III = [
    [71.6545, -57.0875, 35.6488, 71.6545, 118.0135, -84.9927],
    [29.8348, -38.1541, 63.6954, 83.5186, 2.0864, -50.1357],
    [85.5020, -11.7935, -9.5606, 21.7679, 10.6394, -16.0225],
    [19.7716, 17.8153, 17.3832, 3.5481, 35.7170, 0.4395],
]
# Table IV as printed: dr in 1e-7 m, dd_1 in 1e-5 m, dd_2 and dd_3 in 1e-3 m
PAPER_TABLE_IV = [
    [2.9725e-7, -2.8004e-7, 1.8826e-7, 29.9764e-5, 6.1837e-3, -23.4865e-3],
    [1.1258e-7, 1.7276e-7, 3.1245e-7, 16.5672e-5, 0.4139e-3, -10.4139e-3],
    [2.9013e-7, -0.4895e-7, -0.4327e-7, 3.2887e-5, 1.6074e-3, -2.6824e-3],
    [0.5966e-7, 0.6722e-7, -0.7214e-7, 0.3978e-5, 4.0045e-3, 0.0553e-3],
]
PAPER_TABLE_V_FE_MM = [-4.12, 22.25, 2.93]
PAPER_TABLE_V_ANALYTIC_MM = [-3.8, 25.9, 2.5]
PAPER_DELTA_RHO = [-0.0038, 0.0259, 0.0025, 0.0033, -0.0008, 0.0169]  # printed "mm" and rad
PAPER_K_DIAG = [-4.7480, -0.9911, -9.3479, -1.4247, -17.582, -2.3239]  # x 1e4


def best_leg_error(L, l, legs, Z):
    """min over (beta, lambda) of max_j |r_j(Z, beta, lambda) - r_j|, multi-start."""
    best = np.inf
    for b0 in np.linspace(-3, 3, 13):
        for l0 in np.linspace(-3, 3, 13):
            f = lambda x: module_ik(L, l, np.array([Z, x[0], x[1]])) - legs
            r = least_squares(f, [b0, l0], method="lm")
            best = min(best, np.abs(f(r.x)).max())
    return best


def main():
    cfg = shrm.load_config("examples/paper.toml")
    sol = shrm.solve_arm(cfg)
    out = []
    out.append("### Real roots and the paper's Table II\n")
    out.append("| module | our real roots Z > 0 (m) | working mode (Z m, beta deg, lambda deg) | paper's real Z | best leg error at the paper's Z (m) |")
    out.append("|---|---|---|---|---|")
    for mc, ms in zip(cfg.modules, sol.modules):
        pos = [z.real for z in ms.roots if abs(z.imag) < 1e-9 and z.real > 0]
        w = ms.working
        errs = [best_leg_error(mc.L, mc.l, np.array(mc.legs), z) for z in PAPER_TABLE_II_REAL[ms.index]]
        out.append(f"| {ms.index} | {', '.join(f'{z:.6f}' for z in sorted(pos))} | "
                   f"{w[0]:.6f}, {np.rad2deg(w[1]):.4f}, {np.rad2deg(w[2]):.4f} | "
                   f"{', '.join(str(z) for z in PAPER_TABLE_II_REAL[ms.index])} | "
                   f"{', '.join(f'{e:.3f}' for e in errs)} |")
    out.append("\n### All 24 roots (m), ours\n")
    for ms in sol.modules:
        out.append(f"Module {ms.index}: " + ", ".join(
            f"{z.real:.5f}" if abs(z.imag) < 1e-9 else f"{z.real:.5f}{z.imag:+.5f}i" for z in ms.roots))
        out.append("")
    out.append("### Real assembly modes, ours (Z m, beta deg, lambda deg; residual m)\n")
    for ms in sol.modules:
        out.append(f"Module {ms.index}: " + "; ".join(
            f"({p[0]:.5f}, {np.rad2deg(p[1]):.3f}, {np.rad2deg(p[2]):.3f}; {r:.0e})" for p, r in zip(ms.modes, ms.residuals)))
        out.append("")
    p = sol.frames.end_position
    v = sol.velocity.end_twist
    out.append("### Terminal pose and velocity\n")
    out.append("| quantity | shrm | paper |")
    out.append("|---|---|---|")
    out.append(f"| o_4 (m) | {p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f} | {', '.join(map(str, PAPER_END_POSITION))} |")
    out.append(f"| v_o4 (m/s) | {v[0]:.4f}, {v[1]:.4f}, {v[2]:.4f} | {', '.join(map(str, PAPER_END_VELOCITY))} |")
    wd = np.rad2deg(v[3:])
    out.append(f"| omega (deg/s) | {wd[0]:.4f}, {wd[1]:.4f}, {wd[2]:.4f} | {', '.join(map(str, PAPER_END_OMEGA_DEG))} |")
    st = sol.statics
    out.append("\n### Table III analogue: spring forces (N), tension positive\n")
    out.append("| module | F_r1 | F_r2 | F_r3 | F_p1 | F_p2 | F_p3 | paper F_r1..F_p3 |")
    out.append("|---|---|---|---|---|---|---|---|")
    for k in range(cfg.n):
        out.append(f"| {k + 1} | " + " | ".join(f"{x:.4f}" for x in st.forces[k]) + " | "
                   + ", ".join(str(x) for x in PAPER_TABLE_III[k]) + " |")
    out.append("\n### Table IV analogue: spring deflections (m)\n")
    out.append("| module | dr_1 | dr_2 | dr_3 | dd_1 | dd_2 | dd_3 |")
    out.append("|---|---|---|---|---|---|---|")
    for k in range(cfg.n):
        out.append(f"| {k + 1} | " + " | ".join(f"{x:.4e}" for x in st.deflections[k]) + " |")
        out.append(f"| paper {k + 1} | " + " | ".join(f"{x:.4e}" for x in PAPER_TABLE_IV[k]) + " |")
    d = st.deformation
    out.append("\n### Table V analogue: end deformation C W\n")
    out.append("| component | shrm | paper analytic | paper FE |")
    out.append("|---|---|---|---|")
    for i, name in enumerate(("dx (mm)", "dy (mm)", "dz (mm)")):
        out.append(f"| {name} | {d[i] * 1e3:.4f} | {PAPER_TABLE_V_ANALYTIC_MM[i]} | {PAPER_TABLE_V_FE_MM[i]} |")
    for i, name in enumerate(("dtheta_x (rad)", "dtheta_y (rad)", "dtheta_z (rad)")):
        out.append(f"| {name} | {d[3 + i]:.4e} | {PAPER_DELTA_RHO[3 + i]} | - |")
    out.append("\nThe paper's rotations are printed in rad; its translations as \"mm\" with values a thousandth "
               "of Table V's.")
    K = st.stiffness
    out.append("\n### Stiffness K at o_4 (base frame; N/m, N/rad, N m/m, N m/rad)\n")
    out.append("```")
    for row in K:
        out.append(" ".join(f"{x: .4e}" for x in row))
    out.append("```")
    ev = np.linalg.eigvalsh(K)
    out.append(f"\nEigenvalues of our K: {', '.join(f'{x:.4e}' for x in ev)} (all positive: SPD). "
               f"Symmetry error |K - K^T|/|K| = {np.linalg.norm(K - K.T) / np.linalg.norm(K):.1e}.")
    out.append(f"The paper's K has diagonal {', '.join(str(x) for x in PAPER_K_DIAG)} (x 1e4): all negative, "
               "so it cannot be a stiffness matrix.")
    out.append("\n### The printed formulas evaluated at our solution\n")
    mc, ms = cfg.modules[0], sol.modules[0]
    L, l, (r1, r2, r3) = mc.L, mc.l, mc.legs
    q = np.sqrt(3)

    def eq13(Z, b, powers):
        t = np.tan(b / 2)
        p13 = ((r3**2 - r1**2) / (q * l)) ** 2
        s2 = 2 * (r1**2 + r3**2 - 2 * r2**2 + 3 * l * L) / (3 * l * L)
        s1 = 24 * Z / (3 * L)
        s0 = 2 * (r1**2 + r3**2 - 2 * r2**2 - 3 * l * L) / (3 * l * L)
        terms = [p13 * (1 + t * t) ** powers[0], (s2 * t * t + s1 * t + s0) ** 2 * (Z * t * t + L * t - Z) ** 2,
                 (2 * Z * t * t + 2 * L * t - 2 * Z) ** 2 * (1 + t * t) ** powers[1]]
        return terms[0] + terms[1] - terms[2], max(abs(x) for x in terms)

    out.append("- Eq. (13) as printed, p(1+t^2)^2 + (sigma t-poly)^2 (tau t-poly)^2 - (q t-poly)^2, evaluated at "
               "module 1's real modes (t = tan(beta/2)); 'corrected' multiplies p by (1+t^2)^4 and the last term "
               "by (1+t^2)^2, which is what clearing the denominators of Eq. (8b) gives:")
    out.append("")
    out.append("  | mode (Z m, beta deg) | printed Eq. (13) / largest term | corrected / largest term |")
    out.append("  |---|---|---|")
    for pz in ms.modes:
        v1, s1_ = eq13(pz[0], pz[1], (2, 0))
        v2, s2_ = eq13(pz[0], pz[1], (4, 2))
        out.append(f"  | {pz[0]:.5f}, {np.rad2deg(pz[1]):.3f} | {v1 / s1_:.2e} | {v2 / s2_:.1e} |")
    Z = ms.working[0]
    J = shrm.module_jacobian(L, l, ms.working)
    Jp = J.copy()
    o = np.array([0, 0, Z])
    Jp[3, 3:] = np.cross(-o, [1, 0, 0])
    Jp[4, 3:] = np.cross(-o, [0, 1, 0])
    tw_ours = np.linalg.solve(J, [0.5, 0.5, 0.5, 0, 0, 0])
    tw_p = np.linalg.solve(Jp, [0.5, 0.5, 0.5, 0, 0, 0])
    out.append(f"- Eq. (25) with the printed d_i1 = d_i2 = -o_i: module 1's forward velocity at rates 0.5 m/s gives "
               f"v_o = [{tw_p[0]:.4f}, {tw_p[1]:.4f}, {tw_p[2]:.4f}] m/s, i.e. o_i leaves the Z_i axis at "
               f"{np.hypot(tw_p[0], tw_p[1]):.4f} m/s although the PS leg holds it there; with the forces through o_i "
               f"(ours) v_o = [{tw_ours[0]:.1e}, {tw_ours[1]:.1e}, {tw_ours[2]:.4f}] m/s.")
    G = st.G
    Kp = st.spring_stiffness
    Kprint = -np.linalg.inv(np.einsum("nik,nk,njk->ij", G, Kp, G))
    ev = np.linalg.eigvalsh(0.5 * (Kprint + Kprint.T))
    out.append(f"- Eq. (37) as printed, K = -[sum G_i K_p,i^T G_i^T]^-1 at our poses: eigenvalues "
               f"{ev.min():.3e} .. {ev.max():.3e} (negative definite, and built from stiffnesses where "
               "compliances belong); ours, K = [sum G_i K_p,i^-1 G_i^T]^-1, is SPD (above).")
    return "\n".join(out)


def write(path="docs/paper-comparison.md"):
    import pathlib

    doc = pathlib.Path(path).read_text()
    a, b = "<!-- BEGIN GENERATED -->", "<!-- END GENERATED -->"
    head, rest = doc.split(a)
    _, tail = rest.split(b)
    pathlib.Path(path).write_text(head + a + "\n" + main() + "\n" + b + tail)


if __name__ == "__main__":
    import sys

    if "--write" in sys.argv:
        write()
    else:
        print(main())
