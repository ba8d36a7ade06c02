/* The C accelerator of postint_kernels: double-word arithmetic for the entries
 * of A and B, and the time advance scheme y_{n+1} = A y_n + B r_n (eq. 10)
 * for N = 2 states (u, v), 3 (u, v, a) or up to POSTINT_MAX_STATES (a multistep
 * method's history states after them).
 *
 * Included by every method's source (<method>.c). Compiled on first use with
 * `cc -O3 -shared -fPIC -ffp-contract=off` (no -ffast-math, no -march=native):
 * every operation rounds as in IEEE 754, in the same order as the numpy
 * fallback in _dd.py and _step.py, so both give the same bits.
 */

#include <math.h>
#include <stddef.h>

typedef struct { double hi, lo; } dd;

/* ---- double-word arithmetic (Joldes, Muller, Popescu, ACM TOMS 2017), see _dd.py ---- */

static inline dd dd_two_sum(double a, double b) {
    double s = a + b, ap = s - b, bp = s - ap;
    dd r = {s, (a - ap) + (b - bp)};
    return r;
}

static inline dd dd_fast_two_sum(double a, double b) {
    double s = a + b;
    dd r = {s, b - (s - a)};
    return r;
}

static inline void dd_split(double a, double *hi, double *lo) {
    double c = 134217729.0 * a; /* 2**27 + 1 */
    *hi = c - (c - a);
    *lo = a - *hi;
}

static inline dd dd_two_prod(double a, double b) {
    double p = a * b, ah, al, bh, bl;
    dd_split(a, &ah, &al);
    dd_split(b, &bh, &bl);
    dd r = {p, ((ah * bh - p) + ah * bl + al * bh) + al * bl};
    return r;
}

static inline dd dd_from_d(double a) { dd r = {a, 0.0}; return r; }

static inline dd dd_neg(dd x) { dd r = {-x.hi, -x.lo}; return r; }

static inline dd dd_add_d(dd x, double b) {          /* Algorithm 4 */
    dd s = dd_two_sum(x.hi, b);
    return dd_fast_two_sum(s.hi, x.lo + s.lo);
}

static inline dd dd_add(dd x, dd y) {                /* Algorithm 6 */
    dd s = dd_two_sum(x.hi, y.hi), t = dd_two_sum(x.lo, y.lo);
    dd v = dd_fast_two_sum(s.hi, s.lo + t.hi);
    return dd_fast_two_sum(v.hi, t.lo + v.lo);
}

static inline dd dd_mul_d(dd x, double b) {          /* Algorithm 7 */
    dd c = dd_two_prod(x.hi, b);
    dd t = dd_fast_two_sum(c.hi, x.lo * b);
    return dd_fast_two_sum(t.hi, t.lo + c.lo);
}

static inline dd dd_mul(dd x, dd y) {                /* Algorithm 10 */
    dd c = dd_two_prod(x.hi, y.hi);
    double cl2 = x.hi * y.lo + x.lo * y.hi;
    return dd_fast_two_sum(c.hi, c.lo + cl2);
}

static inline dd dd_div_d(dd x, double b) {          /* Algorithm 15 */
    double th = x.hi / b;
    dd p = dd_two_prod(th, b);
    double d = ((x.hi - p.hi) - p.lo) + x.lo;
    return dd_fast_two_sum(th, d / b);
}

static inline dd dd_div(dd x, dd y) {                /* Algorithm 17 */
    double th = x.hi / y.hi;
    dd r = dd_mul_d(y, th);
    dd p = dd_two_sum(x.hi, -r.hi);
    double d = p.hi + ((p.lo - r.lo) + x.lo);
    return dd_fast_two_sum(th, d / y.hi);
}

static inline dd dd_recip_d(double b) { dd one = {1.0, 0.0}; return dd_div_d(one, b); }

/* frexp's mantissa (in [1/2, 1), 0 at 0) and exponent: a = dd_mant(a) * 2**dd_expo(a) */
static inline double dd_mant(double a) { int e; return frexp(a, &e); }
static inline int dd_expo(double a) { int e; (void)frexp(a, &e); return e; }

/* ---- the time advance scheme, eq. (10) ----
 *
 * Forcing sample j of step i (of mode m) is f[i*sn + off[j] (+ m)]: this one
 * layout covers sample arrays (n, S) and (n, S, M) and the blocks of distinct
 * sample times a callable force is evaluated on. Per step, in this order, for
 * each state k (y = [u, v] or [u, v, a]):
 *   l_k = ((B_k0 r0 + B_k1 r1) + B_k2 r2) ...,
 *   y'_k = ((A_k0 u + A_k1 v) + A_k2 a) + l_k,
 * and t[i] = i * dt. N (states) and S (samples) are constants of each method's
 * call, so that the compiler unrolls these loops and keeps A, B and y in registers.
 */

#define POSTINT_INLINE static inline __attribute__((always_inline))

/* the most states a method may carry (u, v, a and a multistep method's history) */
#define POSTINT_MAX_STATES 8

/* One oscillator: a = A row-major (N x N), b = B row-major (N x S), S <= 8; y0 the
 * initial state (N values). U and V receive u and v; the other states (a
 * three-state method's acceleration, a multistep method's history) are carried, not stored. */
POSTINT_INLINE void advance1_impl(const int N, const int S, long n, const double *a, const double *b,
                                  const double *restrict f, long sn, const long *off, double dt,
                                  const double *y0, double *restrict t, double *restrict U,
                                  double *restrict V) {
    double A[POSTINT_MAX_STATES * POSTINT_MAX_STATES], Bm[POSTINT_MAX_STATES][8], y[POSTINT_MAX_STATES];
    long o[8];
    for (int k = 0; k < N * N; k++) A[k] = a[k];
    for (int k = 0; k < N; k++)
        for (int j = 0; j < S; j++) Bm[k][j] = b[k * S + j];
    for (int j = 0; j < S; j++) o[j] = off[j];
    for (int k = 0; k < N; k++) y[k] = y0[k];
    t[0] = 0.0; U[0] = y[0]; V[0] = y[1];
    for (long i = 0; i < n; i++) {
        const double *fi = f + i * sn;
        double l[POSTINT_MAX_STATES], yn[POSTINT_MAX_STATES];
        double r = fi[o[0]];
        for (int k = 0; k < N; k++) l[k] = Bm[k][0] * r;
        for (int j = 1; j < S; j++) {
            r = fi[o[j]];
            for (int k = 0; k < N; k++) l[k] = l[k] + Bm[k][j] * r;
        }
        for (int k = 0; k < N; k++) {
            double s = A[k * N] * y[0] + A[k * N + 1] * y[1];
            for (int c = 2; c < N; c++) s = s + A[k * N + c] * y[c];
            yn[k] = s + l[k];
        }
        for (int k = 0; k < N; k++) y[k] = yn[k];
        t[i + 1] = (double)(i + 1) * dt;
        U[i + 1] = y[0]; V[i + 1] = y[1];
    }
}

/* M modes: a (N*N x M) and b (N*S x M) coefficient-major (row k*N + c of a is A[k, c]
 * of every mode); U, V (n + 1) x M with row 0 the initial state; Y2 ((N - 2) x M) the
 * initial states after u and v (a three-state method's accelerations, a multistep
 * method's history), updated in place; modal = 0: one load for every mode. */
POSTINT_INLINE void advance_modes_impl(const int N, const int S, const int modal, long n, long M,
                                       const double *a, const double *b, const double *f, long sn,
                                       const long *off, double dt, double *t, double *U,
                                       double *V, double *restrict Y2) {
    const double *restrict ak[POSTINT_MAX_STATES * POSTINT_MAX_STATES], *restrict bk[POSTINT_MAX_STATES][8];
    long o[8];
    for (int k = 0; k < N * N; k++) ak[k] = a + k * M;
    for (int k = 0; k < N; k++)
        for (int j = 0; j < S; j++) bk[k][j] = b + (k * S + j) * M;
    for (int j = 0; j < S; j++) o[j] = off[j];
    t[0] = 0.0;
    for (long i = 0; i < n; i++) {
        const double *restrict fi = f + i * sn;
        const double *restrict Ui = U + i * M, *restrict Vi = V + i * M;
        double *restrict Un = U + (i + 1) * M, *restrict Vn = V + (i + 1) * M;
        const double *restrict rp[8];
        double rv[8];
        for (int j = 0; j < S; j++) {
            rp[j] = fi + o[j];
            rv[j] = modal ? 0.0 : fi[o[j]];
        }
        for (long m = 0; m < M; m++) {
            double l[POSTINT_MAX_STATES], yn[POSTINT_MAX_STATES], y[POSTINT_MAX_STATES];
            y[0] = Ui[m];
            y[1] = Vi[m];
            for (int c = 2; c < N; c++) y[c] = Y2[(c - 2) * M + m];
            for (int k = 0; k < N; k++) l[k] = bk[k][0][m] * (modal ? rp[0][m] : rv[0]);
            for (int j = 1; j < S; j++)
                for (int k = 0; k < N; k++) l[k] = l[k] + bk[k][j][m] * (modal ? rp[j][m] : rv[j]);
            for (int k = 0; k < N; k++) {
                double s = ak[k * N][m] * y[0] + ak[k * N + 1][m] * y[1];
                for (int c = 2; c < N; c++) s = s + ak[k * N + c][m] * y[c];
                yn[k] = s + l[k];
            }
            Un[m] = yn[0]; Vn[m] = yn[1];
            for (int c = 2; c < N; c++) Y2[(c - 2) * M + m] = yn[c];
        }
        t[i + 1] = (double)(i + 1) * dt;
    }
}

/* Two states, one load per mode with two or three samples, the common cases, written
 * out: GCC compiles these about 10% faster than the general loop above. */
static void advance_modal_3(long n, long M, const double *a, const double *b, const double *f,
                            long sn, const long *off, double dt, double *t, double *U, double *V) {
    const double *restrict a00 = a, *restrict a01 = a + M, *restrict a10 = a + 2 * M,
                           *restrict a11 = a + 3 * M;
    const double *restrict b00 = b, *restrict b01 = b + M, *restrict b02 = b + 2 * M,
                           *restrict b10 = b + 3 * M, *restrict b11 = b + 4 * M,
                           *restrict b12 = b + 5 * M;
    const long o0 = off[0], o1 = off[1], o2 = off[2];
    t[0] = 0.0;
    for (long i = 0; i < n; i++) {
        const double *restrict r0 = f + i * sn + o0, *restrict r1 = f + i * sn + o1,
                               *restrict r2 = f + i * sn + o2;
        const double *restrict Ui = U + i * M, *restrict Vi = V + i * M;
        double *restrict Un = U + (i + 1) * M, *restrict Vn = V + (i + 1) * M;
        for (long m = 0; m < M; m++) {
            const double lu = (b00[m] * r0[m] + b01[m] * r1[m]) + b02[m] * r2[m];
            const double lv = (b10[m] * r0[m] + b11[m] * r1[m]) + b12[m] * r2[m];
            const double u = Ui[m], v = Vi[m];
            Un[m] = (a00[m] * u + a01[m] * v) + lu;
            Vn[m] = (a10[m] * u + a11[m] * v) + lv;
        }
        t[i + 1] = (double)(i + 1) * dt;
    }
}

static void advance_modal_2(long n, long M, const double *a, const double *b, const double *f,
                            long sn, const long *off, double dt, double *t, double *U, double *V) {
    const double *restrict a00 = a, *restrict a01 = a + M, *restrict a10 = a + 2 * M,
                           *restrict a11 = a + 3 * M;
    const double *restrict b00 = b, *restrict b01 = b + M, *restrict b10 = b + 2 * M,
                           *restrict b11 = b + 3 * M;
    const long o0 = off[0], o1 = off[1];
    t[0] = 0.0;
    for (long i = 0; i < n; i++) {
        const double *restrict r0 = f + i * sn + o0, *restrict r1 = f + i * sn + o1;
        const double *restrict Ui = U + i * M, *restrict Vi = V + i * M;
        double *restrict Un = U + (i + 1) * M, *restrict Vn = V + (i + 1) * M;
        for (long m = 0; m < M; m++) {
            const double lu = b00[m] * r0[m] + b01[m] * r1[m];
            const double lv = b10[m] * r0[m] + b11[m] * r1[m];
            const double u = Ui[m], v = Vi[m];
            Un[m] = (a00[m] * u + a01[m] * v) + lu;
            Vn[m] = (a10[m] * u + a11[m] * v) + lv;
        }
        t[i + 1] = (double)(i + 1) * dt;
    }
}

POSTINT_INLINE void advance_modes(const int N, const int S, long n, long M, const double *a,
                                  const double *b, const double *f, long sn, const long *off,
                                  int modal, double dt, double *t, double *U, double *V,
                                  double *Y2) {
    if (modal) {
        if (N == 2 && S == 2) advance_modal_2(n, M, a, b, f, sn, off, dt, t, U, V);
        else if (N == 2 && S == 3) advance_modal_3(n, M, a, b, f, sn, off, dt, t, U, V);
        else advance_modes_impl(N, S, 1, n, M, a, b, f, sn, off, dt, t, U, V, Y2);
    } else {
        advance_modes_impl(N, S, 0, n, M, a, b, f, sn, off, dt, t, U, V, Y2);
    }
}

/* ---- one call per integrate: A and B of each mode, then the recursion ----
 *
 * ctypes costs about a microsecond per call and per array argument, so that
 * integrate with one mode and a few steps is dominated by its calls: these
 * entry points do in C, in one call, what integrate did in several (A, B,
 * their finiteness, the recursion, the finiteness of the last state), with the
 * same operations in the same order, hence the same bits. A method's source
 * (<method>.c) wraps them with its point functions, parameters, N and S.
 *
 * Return value: 0 when everything is finite, 1 when an entry of A is not, 2
 * when one of B is not (the recursion is then not run), 3 when the last state
 * is not (NaN and inf persist through the recursion, so it is finite exactly
 * when every state is), -1 when the scratch memory cannot be allocated. The
 * caller recomputes what it needs for its error message.
 */

#include <stdlib.h>

typedef void (*postint_ab_fn)(const double *x, double *a, double *b);

POSTINT_INLINE int postint_all_finite(const double *x, long k) {
    for (long i = 0; i < k; i++)
        if (!__builtin_isfinite(x[i])) return 0;
    return 1;
}

/* The distinct sample times of a callable force, as _step.sample_times: block i
 * holds, for each position k, t_i + (num[k] dt) / den[k] (t_i itself for num = 0),
 * or t_i + num[k] dt for den = 0 (an irrational fraction); then t_n when closed. */
POSTINT_INLINE void postint_sample_times(long n, const int K, const double *num, const double *den,
                                         const int closed, double dt, double *t) {
    for (long i = 0; i < n; i++) {
        const double tn = (double)i * dt;
        for (int k = 0; k < K; k++) {
            if (den[k] == 0.0) t[K * i + k] = tn + num[k] * dt;
            else if (num[k] == 0.0) t[K * i + k] = tn;
            else t[K * i + k] = tn + (num[k] * dt) / den[k];
        }
    }
    if (closed) t[K * n] = (double)n * dt;
}

/* One oscillator; x = [Omega, dt, xi, params...] the point's inputs (Omega = omega*dt),
 * y0 the initial state. Sample j of step i is f[i*sn + off_j] with off_j = grid[j]
 * (on_grid) or j. */
POSTINT_INLINE int postint_integrate1(postint_ab_fn ab, const int N, const int S, const long *grid,
                                      const double *x, long n, const double *f, long sn, int on_grid,
                                      const double *y0, double *t, double *U, double *V) {
    double a[POSTINT_MAX_STATES * POSTINT_MAX_STATES], b[POSTINT_MAX_STATES * 8];
    long off[8];
    ab(x, a, b);
    if (!postint_all_finite(a, N * N)) return 1;
    if (!postint_all_finite(b, N * S)) return 2;
    for (int j = 0; j < S; j++) off[j] = on_grid ? grid[j] : j;
    advance1_impl(N, S, n, a, b, f, sn, off, x[1], y0, t, U, V);
    return (__builtin_isfinite(U[n]) && __builtin_isfinite(V[n])) ? 0 : 3;
}

/* M modes: x[1] = dt and x[3...] the parameters are set by the caller; x[0] and x[2]
 * are set here per mode (omega[m]*dt and xi[m]). Row 0 of U and V holds the initial
 * state, Y2 the initial states after u and v, (N - 2) x M (updated in place; NULL for
 * two states). The offsets are those of postint_integrate1 times M for one load per mode. */
POSTINT_INLINE int postint_integrate_modes(postint_ab_fn ab, const int N, const int S, const long *grid,
                                           double *x, long n, long M, const double *omega,
                                           const double *xi, const double *f, long sn, int on_grid,
                                           int modal, double *t, double *U, double *V, double *Y2) {
    const double dt = x[1];
    double a[POSTINT_MAX_STATES * POSTINT_MAX_STATES], b[POSTINT_MAX_STATES * 8];
    long off[8];
    int bad_a = 0, bad_b = 0, status = 0;
    const long na = N * N, nb = N * S;
    double *coef = (double *)malloc(sizeof(double) * (size_t)((na + nb) * M + 1));
    if (coef == NULL) return -1;
    for (long m = 0; m < M; m++) { /* coefficient-major, so that the loop over modes is contiguous */
        x[0] = omega[m] * dt;
        x[2] = xi[m];
        ab(x, a, b);
        bad_a |= !postint_all_finite(a, na);
        bad_b |= !postint_all_finite(b, nb);
        for (long k = 0; k < na; k++) coef[k * M + m] = a[k];
        for (long k = 0; k < nb; k++) coef[(na + k) * M + m] = b[k];
    }
    if (bad_a) {
        status = 1;
    } else if (bad_b) {
        status = 2;
    } else {
        for (int j = 0; j < S; j++) off[j] = (on_grid ? grid[j] : j) * (modal ? M : 1);
        advance_modes(N, S, n, M, coef, coef + na * M, f, sn, off, modal, dt, t, U, V, Y2);
        for (long m = 0; m < M; m++)
            if (!__builtin_isfinite(U[n * M + m]) || !__builtin_isfinite(V[n * M + m])) { status = 3; break; }
    }
    free(coef);
    return status;
}
