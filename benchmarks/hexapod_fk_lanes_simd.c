/* An experiment, not used by shrm: the cost of one Newton iteration of the 6-UPS homotopy per
 * path when the 40 paths are SIMD lanes, compiled by GCC's auto-vectoriser instead of numba
 * (docs/hexapod-fk.md, "Lanes: measured, not kept").  The kernel of benchmarks/hexapod_fk_lanes.py
 * in C: structure of arrays (real and imaginary parts apart, the lane innermost, LANES a
 * compile-time constant), the augmented system [J | -H | -dH/dtau] of every lane (evaluate),
 * Gaussian elimination with per-lane row pivots on |Re| + |Im| applied by compare-and-select,
 * back substitution (eliminate).  Random data; prints the CPU time per lane and iteration.
 *
 *   gcc -O3 -march=native -o /tmp/lanes benchmarks/hexapod_fk_lanes_simd.c -lm && /tmp/lanes 40
 *   gcc -O3 -march=native -fno-tree-vectorize ...     (the same loops, not vectorised)
 *   gcc -O3 -march=native -DNOPIV ...                  (no pivoting: the floor of the elimination)
 */
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <time.h>
#define L 40
#define NX 8
#define NA 10
static double Ar[NX][NA][L], Ai[NX][NA][L], Rr[NA][L], Ri[NA][L], best[L], ivr[L], ivi[L], fr[L], fi[L], ok[L];
static long piv[L];
static double Xr[8][L], Xi[8][L], taur[L], taui[L];
static double Q0r[6][7], Q0i[6][7], QDr[6][7], QDi[6][7], cr[8], ci[8];
typedef struct { double r, i; } cx;
static inline cx mk(double r, double i) { cx z = {r, i}; return z; }
static inline cx add(cx a, cx b) { return mk(a.r + b.r, a.i + b.i); }
static inline cx sub(cx a, cx b) { return mk(a.r - b.r, a.i - b.i); }
static inline cx mul(cx a, cx b) { return mk(a.r * b.r - a.i * b.i, a.r * b.i + a.i * b.r); }
static inline cx scl(double s, cx a) { return mk(s * a.r, s * a.i); }
static inline void leg(cx e0, cx e1, cx e2, cx e3, cx d0, cx d1, cx d2, cx s0, cx s1, cx s2, cx *o) {
  o[0] = add(add(mul(d0, e1), mul(d1, e2)), mul(d2, e3));
  o[1] = sub(scl(-1, mul(d0, e0)), sub(mul(s1, e3), mul(s2, e2)));
  o[2] = sub(scl(-1, mul(d1, e0)), sub(mul(s2, e1), mul(s0, e3)));
  o[3] = sub(scl(-1, mul(d2, e0)), sub(mul(s0, e2), mul(s1, e1)));
}
static void evaluate(int n) {
  for (int j = 0; j < 6; j++) {
    cx q0[7], qd[7];
    for (int m = 0; m < 7; m++) { q0[m] = mk(Q0r[j][m], Q0i[j][m]); qd[m] = mk(QDr[j][m], QDi[j][m]); }
#pragma GCC ivdep
    for (int l = 0; l < n; l++) {
      cx tau = mk(taur[l], taui[l]), q[7], e[4], g[4], nn[4], u[4], w[4], m[4];
      for (int k = 0; k < 7; k++) q[k] = add(q0[k], mul(tau, qd[k]));
      for (int k = 0; k < 4; k++) { e[k] = mk(Xr[k][l], Xi[k][l]); g[k] = mk(Xr[4 + k][l], Xi[4 + k][l]); }
      leg(e[0], e[1], e[2], e[3], q[0], q[1], q[2], q[3], q[4], q[5], nn);
      cx ee = mk(0, 0), uu = mk(0, 0), um = mk(0, 0);
      for (int k = 0; k < 4; k++) { u[k] = sub(nn[k], scl(2, g[k])); ee = add(ee, mul(e[k], e[k])); uu = add(uu, mul(u[k], u[k])); }
      leg(u[0], u[1], u[2], u[3], q[0], q[1], q[2], q[3], q[4], q[5], w);
      leg(e[0], e[1], e[2], e[3], qd[0], qd[1], qd[2], qd[3], qd[4], qd[5], m);
      for (int k = 0; k < 4; k++) um = add(um, mul(u[k], m[k]));
      cx row[10];
      for (int k = 0; k < 4; k++) { row[k] = scl(-2, add(w[k], mul(q[6], e[k]))); row[4 + k] = scl(-4, u[k]); }
      row[8] = scl(-1, sub(uu, mul(q[6], ee)));
      row[9] = scl(-1, sub(scl(2, um), mul(qd[6], ee)));
      for (int k = 0; k < 10; k++) { Ar[1 + j][k][l] = row[k].r; Ai[1 + j][k][l] = row[k].i; }
    }
  }
#pragma GCC ivdep
  for (int l = 0; l < n; l++) {
    double sr = -1, si = 0, hr = 0, hi = 0;
    for (int k = 0; k < 8; k++) { sr += cr[k] * Xr[k][l] - ci[k] * Xi[k][l]; si += cr[k] * Xi[k][l] + ci[k] * Xr[k][l]; Ar[7][k][l] = cr[k]; Ai[7][k][l] = ci[k]; }
    for (int k = 0; k < 4; k++) { hr += Xr[k][l] * Xr[4+k][l] - Xi[k][l] * Xi[4+k][l]; hi += Xr[k][l] * Xi[4+k][l] + Xi[k][l] * Xr[4+k][l];
      Ar[0][k][l] = Xr[4+k][l]; Ai[0][k][l] = Xi[4+k][l]; Ar[0][4+k][l] = Xr[k][l]; Ai[0][4+k][l] = Xi[k][l]; }
    Ar[0][8][l] = -hr; Ai[0][8][l] = -hi; Ar[0][9][l] = 0; Ai[0][9][l] = 0;
    Ar[7][8][l] = -sr; Ai[7][8][l] = -si; Ar[7][9][l] = 0; Ai[7][9][l] = 0;
  }
}
static void eliminate(int n) {
  for (int col = 0; col < NX; col++) {
#ifndef NOPIV
    for (int l = 0; l < n; l++) { best[l] = fabs(Ar[col][col][l]) + fabs(Ai[col][col][l]); piv[l] = col; }
    for (int i = col + 1; i < NX; i++)
      for (int l = 0; l < n; l++) { double v = fabs(Ar[i][col][l]) + fabs(Ai[i][col][l]); int m = v > best[l]; best[l] = m ? v : best[l]; piv[l] = m ? i : piv[l]; }
    for (int l = 0; l < n; l++) ok[l] = (ok[l] != 0 && best[l] > 0) ? 1.0 : 0.0;
    for (int k = col; k < NA; k++) {
      for (int l = 0; l < n; l++) { Rr[k][l] = Ar[col][k][l]; Ri[k][l] = Ai[col][k][l]; }
      for (int i = col + 1; i < NX; i++)
        for (int l = 0; l < n; l++) { int m = piv[l] == i; Rr[k][l] = m ? Ar[i][k][l] : Rr[k][l]; Ri[k][l] = m ? Ai[i][k][l] : Ri[k][l]; }
    }
#else
    for (int k = col; k < NA; k++) for (int l = 0; l < n; l++) { Rr[k][l] = Ar[col][k][l]; Ri[k][l] = Ai[col][k][l]; piv[l] = -1; }
#endif
    for (int l = 0; l < n; l++) { double a = Rr[col][l], b = Ri[col][l], q = 1 / (a * a + b * b); ivr[l] = a * q; ivi[l] = -b * q; }
    for (int i = col + 1; i < NX; i++) {
      for (int l = 0; l < n; l++) { int m = piv[l] == i; double a = m ? Ar[col][col][l] : Ar[i][col][l], b = m ? Ai[col][col][l] : Ai[i][col][l];
        fr[l] = a * ivr[l] - b * ivi[l]; fi[l] = a * ivi[l] + b * ivr[l]; }
      for (int k = col + 1; k < NA; k++)
#pragma GCC ivdep
        for (int l = 0; l < n; l++) { int m = piv[l] == i; double a = m ? Ar[col][k][l] : Ar[i][k][l], b = m ? Ai[col][k][l] : Ai[i][k][l];
          Ar[i][k][l] = a - (fr[l] * Rr[k][l] - fi[l] * Ri[k][l]); Ai[i][k][l] = b - (fr[l] * Ri[k][l] + fi[l] * Rr[k][l]); }
    }
    for (int k = col; k < NA; k++) for (int l = 0; l < n; l++) { Ar[col][k][l] = Rr[k][l]; Ai[col][k][l] = Ri[k][l]; }
  }
  for (int i = NX - 1; i >= 0; i--) {
    for (int k = i + 1; k < NX; k++) for (int r = NX; r < NA; r++)
#pragma GCC ivdep
      for (int l = 0; l < n; l++) { double a = Ar[i][k][l], b = Ai[i][k][l], yr = Ar[k][r][l], yi = Ai[k][r][l];
        Ar[i][r][l] -= a * yr - b * yi; Ai[i][r][l] -= a * yi + b * yr; }
    for (int l = 0; l < n; l++) { double a = Ar[i][i][l], b = Ai[i][i][l], q = 1 / (a * a + b * b); a *= q; b *= -q;
      for (int r = NX; r < NA; r++) { double yr = Ar[i][r][l], yi = Ai[i][r][l]; Ar[i][r][l] = yr * a - yi * b; Ai[i][r][l] = yr * b + yi * a; } }
  }
}
int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 40, reps = 200000;
  srand(1);
  for (int j = 0; j < 6; j++) for (int m = 0; m < 7; m++) { Q0r[j][m] = rand() / (double)RAND_MAX; Q0i[j][m] = rand() / (double)RAND_MAX; QDr[j][m] = rand() / (double)RAND_MAX; QDi[j][m] = rand() / (double)RAND_MAX; }
  for (int k = 0; k < 8; k++) { cr[k] = rand() / (double)RAND_MAX; ci[k] = rand() / (double)RAND_MAX; for (int l = 0; l < L; l++) { Xr[k][l] = rand() / (double)RAND_MAX; Xi[k][l] = rand() / (double)RAND_MAX; } }
  for (int l = 0; l < L; l++) { taur[l] = 0.3; taui[l] = 0.1; ok[l] = 1; }
  double chk = 0; clock_t c0 = clock();
  for (int r = 0; r < reps; r++) { evaluate(n); chk += Ar[3][3][r % n]; }
  clock_t c1 = clock();
  for (int r = 0; r < reps; r++) { evaluate(n); eliminate(n); chk += Ar[3][8][r % n]; }
  clock_t c2 = clock();
  double te = (double)(c1 - c0) / CLOCKS_PER_SEC / reps / n * 1e6, tt = (double)(c2 - c1) / CLOCKS_PER_SEC / reps / n * 1e6;
  printf("n=%d: evaluate %.3f us, evaluate+eliminate %.3f us per lane-iteration (chk %g)\n", n, te, tt, chk);
  return 0;
}
