/*
 * dvatool.design.optimise._cpeak: the optimisers' peak objective and Nelder-Mead, in C.
 *
 * The same measure, the same operations in the same order as stack.py's measures() (the
 * full-grid path) for absorbers without frequency-dependent springs (physics.md §2):
 *
 *   - |R| = r^2 |h_rr - u^T (diag(1/Z) + H_DD)^-1 v| on each target's log grid, from the
 *     host's Woodbury blocks there (precomputed), 1/Z = 1/kappa - 1/(omega^2 J_a),
 *     kappa = k_a (1 + j eta) + j omega c_a;
 *   - the CANDIDATES largest interior local maxima of |R| in each host's band, each refined by
 *     REFINE_STEPS steps of successive parabolic interpolation of log|R| in log omega
 *     (stencil +-h, h / 4 per step, inside the band), |R| there from the modal sum of the
 *     host's own station pairs (physics.md §1); the resonance peak is the largest |R| seen,
 *     the band maximum where there is no interior maximum;
 *   - the objective: over the targets, the sum of the worst host's log(peak / reference);
 *     +inf where not finite (OptimisationProblem.objectives);
 *
 * and scipy's bounded Nelder-Mead (simplex.py: reflection 1, expansion 2, contractions 1/2,
 * shrink 1/2, every vertex clipped to the bounds, convergence on xatol and fatol, at most
 * maxfev evaluations) on that objective in the free log-parameters: k_a = k0 exp(z) or
 * c_a = c0 exp(z) of the absorbers being optimised (search.py's apply_batch).
 *
 * Complex division is numpy's (Smith's algorithm), moduli are hypot, so values agree with
 * the numpy path to round-off (tests/identities/test_optimise_ckernel.py). Built at install
 * time when a C compiler is there (setup.py, optional); without it the numpy path runs.
 * Arrays come in through the buffer protocol (C-contiguous float64, complex as (re, im)
 * pairs), so the module needs no numpy headers to build.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#define REFINE_STEPS 3
#define CANDIDATES 3
#define MAX_ABS 8
#define MAX_FREE 64

typedef struct {
    double re, im;
} cplx;

static inline cplx cx(double re, double im)
{
    cplx z = {re, im};
    return z;
}
static inline cplx cadd(cplx a, cplx b) { return cx(a.re + b.re, a.im + b.im); }
static inline cplx csub(cplx a, cplx b) { return cx(a.re - b.re, a.im - b.im); }
static inline cplx cmul(cplx a, cplx b)
{
    return cx(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
}
/* numpy's complex division (Smith's algorithm) */
static inline cplx cdiv(cplx a, cplx b)
{
    double br = fabs(b.re), bi = fabs(b.im);
    if (br >= bi) {
        if (br == 0.0 && bi == 0.0)
            return cx(a.re / br, a.im / br);
        double rat = b.im / b.re, scl = 1.0 / (b.re + b.im * rat);
        return cx((a.re + a.im * rat) * scl, (a.im - a.re * rat) * scl);
    }
    double rat = b.re / b.im, scl = 1.0 / (b.im + b.re * rat);
    return cx((a.re * rat + a.im) * scl, (a.im * rat - a.re) * scl);
}
/* np.maximum: NaN if either is NaN */
static inline double nmax(double a, double b)
{
    if (a != a || b != b)
        return NAN;
    return a > b ? a : b;
}
/* np.minimum: NaN if either is NaN */
static inline double nmin(double a, double b)
{
    if (a != a || b != b)
        return NAN;
    return a < b ? a : b;
}
/* np.minimum(np.maximum(x, lo), hi), np.clip without its wrapper */
static inline double clampd(double x, double lo, double hi) { return nmin(nmax(x, lo), hi); }

/* ---------------------------------------------------------------------------------------- */
/* The context: the arrays of one problem's peak targets (see ckernel.py for their layout)   */
/* ---------------------------------------------------------------------------------------- */

enum {
    DIMS, OFFSETS, HOSTS, X, OMEGA, INV_MASS, RR, U, V, DD, INBAND, LO, HI, STEP, REFERENCE, WK2, JD,
    WEIGHTS, INERTIA, K, C, ETA, FREE, N_CTX
};
static const char *CTX_NAMES[N_CTX] = {"dims", "offsets", "hosts", "x", "omega", "inv_mass", "rr", "u",
                                       "v", "dd", "inband", "lo", "hi", "step", "reference",
                                       "wk2", "jd", "weights", "inertia", "k", "c", "eta",
                                       "free"};

typedef struct {
    Py_buffer view;
    int held;
} Arr;

#define MAX_TARGETS 64

/* Target t: grid points offsets[t]..offsets[t+1] (x, omega, 1/(omega^2 J)); n_h[t] = n_r
   n_s[t] hosts (station-major: host h is station h / n_s[t], scaled host h % n_s[t]) at
   host_at[t] (band edges, references, peaks); its host-grid block (n_h[t], n_f) at cell[t] (the
   Woodbury blocks, band masks); its scaled hosts' modes at scaled_at[t] */
typedef struct {
    int A, K, n_r, n_t, n_free, Q;
    Py_ssize_t N, HG, H, S;
    double r2;
    Py_ssize_t offsets[MAX_TARGETS + 1], cell[MAX_TARGETS + 1], host_at[MAX_TARGETS + 1],
        scaled_at[MAX_TARGETS + 1];
    int n_s[MAX_TARGETS], n_h[MAX_TARGETS];
    const double *x, *omega, *inv_mass, *inband, *lo, *hi, *step, *reference, *wk2, *jd,
        *weights, *inertia, *k, *c, *eta, *free;
    const cplx *rr, *u, *v, *dd;
    cplx *pre; /* design-independent products of the grid scan (grid_square), per cell */
    Arr arr[N_CTX];
} Ctx;

static void release(Arr *arrays, int n)
{
    for (int i = 0; i < n; i++) {
        if (arrays[i].held) {
            PyBuffer_Release(&arrays[i].view);
            arrays[i].held = 0;
        }
    }
}

static void close_ctx(Ctx *c)
{
    release(c->arr, N_CTX);
    if (c->pre != NULL) {
        PyMem_RawFree(c->pre);
        c->pre = NULL;
    }
}

static int get_buffer(PyObject *obj, Arr *arr, const char *name, int writable)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, &arr->view, flags) != 0) {
        PyErr_Format(PyExc_TypeError, "%s: a C-contiguous%s float64 array is needed", name,
                     writable ? " writable" : "");
        return -1;
    }
    arr->held = 1;
    const char *fmt = arr->view.format;
    if (arr->view.itemsize != 8 || fmt == NULL
        || !(strcmp(fmt, "d") == 0 || strcmp(fmt, "<d") == 0 || strcmp(fmt, "=d") == 0)) {
        PyErr_Format(PyExc_TypeError, "%s: float64 expected (format %s)", name,
                     fmt ? fmt : "?");
        return -1;
    }
    return 0;
}

static Py_ssize_t length(const Arr *a) { return a->view.len / 8; }

static int check_len(Ctx *c, int i, Py_ssize_t n)
{
    if (length(&c->arr[i]) != n) {
        PyErr_Format(PyExc_ValueError, "%s: %zd values expected, got %zd", CTX_NAMES[i], n,
                     length(&c->arr[i]));
        return -1;
    }
    return 0;
}

static int open_ctx(PyObject *tuple, Ctx *c)
{
    memset(c, 0, sizeof *c);
    if (!PyTuple_Check(tuple) || PyTuple_GET_SIZE(tuple) != N_CTX) {
        PyErr_Format(PyExc_TypeError, "context: a tuple of %d arrays is needed", N_CTX);
        return -1;
    }
    for (int i = 0; i < N_CTX; i++)
        if (get_buffer(PyTuple_GET_ITEM(tuple, i), &c->arr[i], CTX_NAMES[i], 0) != 0)
            return -1;
#define D(i) ((const double *)c->arr[i].view.buf)
    if (check_len(c, DIMS, 6) != 0)
        return -1;
    const double *d = D(DIMS);
    c->A = (int)d[0];
    c->K = (int)d[1];
    c->n_r = (int)d[2];
    c->n_t = (int)d[3];
    c->n_free = (int)d[4];
    c->r2 = d[5];
    c->Q = 1 + c->A + c->A * c->A;
    if (c->A < 1 || c->A > MAX_ABS || c->K < 1 || c->n_r < 1 || c->n_t < 1
        || c->n_t > MAX_TARGETS || c->n_free < 1 || c->n_free > MAX_FREE) {
        PyErr_SetString(PyExc_ValueError, "context: dimensions out of range");
        return -1;
    }
    int A = c->A, n_t = c->n_t;
    if (check_len(c, OFFSETS, n_t + 1) != 0 || check_len(c, HOSTS, n_t) != 0)
        return -1;
    c->cell[0] = c->host_at[0] = c->scaled_at[0] = 0;
    for (int t = 0; t <= n_t; t++)
        c->offsets[t] = (Py_ssize_t)D(OFFSETS)[t];
    for (int t = 0; t < n_t; t++) {
        c->n_s[t] = (int)D(HOSTS)[t];
        c->n_h[t] = c->n_r * c->n_s[t];
        Py_ssize_t n_f = c->offsets[t + 1] - c->offsets[t];
        if (c->n_s[t] < 1 || n_f < 3) {
            PyErr_SetString(PyExc_ValueError, "context: a target without hosts or grid");
            return -1;
        }
        c->cell[t + 1] = c->cell[t] + c->n_h[t] * n_f;
        c->host_at[t + 1] = c->host_at[t] + c->n_h[t];
        c->scaled_at[t + 1] = c->scaled_at[t] + c->n_s[t];
    }
    Py_ssize_t N = c->N = c->offsets[n_t], HG = c->HG = c->cell[n_t];
    Py_ssize_t H = c->H = c->host_at[n_t], S = c->S = c->scaled_at[n_t];
    Py_ssize_t want[N_CTX] = {6,       n_t + 1, n_t,           N,
                              N,       A * N,   2 * HG,        2 * A * HG,
                              2 * A * HG,       2 * A * A * HG, HG,
                              H,       H,       n_t,           H,
                              S * c->K, S * c->K, (Py_ssize_t)c->n_r * c->K * c->Q,
                              A,       A,       A,             A,
                              3 * c->n_free};
    for (int i = 0; i < N_CTX; i++)
        if (check_len(c, i, want[i]) != 0)
            return -1;
    c->x = D(X);
    c->omega = D(OMEGA);
    c->inv_mass = D(INV_MASS);
    c->rr = (const cplx *)D(RR);
    c->u = (const cplx *)D(U);
    c->v = (const cplx *)D(V);
    c->dd = (const cplx *)D(DD);
    c->inband = D(INBAND);
    c->lo = D(LO);
    c->hi = D(HI);
    c->step = D(STEP);
    c->reference = D(REFERENCE);
    c->wk2 = D(WK2);
    c->jd = D(JD);
    c->weights = D(WEIGHTS);
    c->inertia = D(INERTIA);
    c->k = D(K);
    c->c = D(C);
    c->eta = D(ETA);
    c->free = D(FREE);
#undef D
    for (int f = 0; f < c->n_free; f++) {
        int i = (int)c->free[3 * f];
        if (i < 0 || i >= A) {
            PyErr_SetString(PyExc_ValueError, "context: a free parameter's absorber index");
            return -1;
        }
    }
    /* R's products that do not depend on the design, per host and grid point (1-2 absorbers) */
    if (A <= 2) {
        int per = A == 1 ? 1 : 4;
        c->pre = PyMem_RawMalloc(sizeof(cplx) * (size_t)(per * HG));
        if (c->pre == NULL) {
            PyErr_NoMemory();
            return -1;
        }
        for (Py_ssize_t i = 0; i < HG; i++) {
            cplx *q = c->pre + i * per;
            cplx u0 = c->u[i], v0 = c->v[i];
            if (A == 1) {
                q[0] = cmul(u0, v0);
                continue;
            }
            cplx u1 = c->u[HG + i], v1 = c->v[HG + i];
            cplx b = c->dd[HG + i], cc = c->dd[2 * HG + i];
            q[0] = cmul(u0, v0);
            q[1] = cmul(u1, v1);
            q[2] = cadd(cmul(cmul(u0, b), v1), cmul(cmul(u1, cc), v0));
            q[3] = cmul(b, cc);
        }
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* Receptance                                                                                */
/* ---------------------------------------------------------------------------------------- */

/* r = rr - u^T (diag(comp) + dd)^-1 v: the one and two absorber forms of stack._woodbury,
   written out as there; beyond, Gaussian elimination with partial pivoting on |re| + |im|
   (LAPACK's zgesv, whose round-off it does not reproduce) */
static cplx woodbury(int A, cplx rr, const cplx *u, const cplx *v, const cplx *dd,
                     const cplx *comp)
{
    if (A == 1)
        return csub(rr, cdiv(cmul(u[0], v[0]), cadd(comp[0], dd[0])));
    if (A == 2) {
        cplx a = cadd(dd[0], comp[0]), d = cadd(dd[3], comp[1]);
        cplx b = dd[1], cc = dd[2];
        cplx det = csub(cmul(a, d), cmul(b, cc));
        cplx t0 = cmul(u[0], csub(cmul(d, v[0]), cmul(b, v[1])));
        cplx t1 = cmul(u[1], csub(cmul(a, v[1]), cmul(cc, v[0])));
        return csub(rr, cdiv(cadd(t0, t1), det));
    }
    cplx m[MAX_ABS][MAX_ABS], y[MAX_ABS];
    for (int i = 0; i < A; i++) {
        for (int j = 0; j < A; j++)
            m[i][j] = dd[i * A + j];
        m[i][i] = cadd(m[i][i], comp[i]);
        y[i] = v[i];
    }
    for (int col = 0; col < A; col++) {
        int piv = col;
        double best = fabs(m[col][col].re) + fabs(m[col][col].im);
        for (int i = col + 1; i < A; i++) {
            double s = fabs(m[i][col].re) + fabs(m[i][col].im);
            if (s > best) {
                best = s;
                piv = i;
            }
        }
        if (piv != col) {
            for (int j = 0; j < A; j++) {
                cplx t = m[col][j];
                m[col][j] = m[piv][j];
                m[piv][j] = t;
            }
            cplx t = y[col];
            y[col] = y[piv];
            y[piv] = t;
        }
        for (int i = col + 1; i < A; i++) {
            cplx f = cdiv(m[i][col], m[col][col]);
            for (int j = col + 1; j < A; j++)
                m[i][j] = csub(m[i][j], cmul(f, m[col][j]));
            y[i] = csub(y[i], cmul(f, y[col]));
        }
    }
    for (int i = A - 1; i >= 0; i--) {
        cplx s = y[i];
        for (int j = i + 1; j < A; j++)
            s = csub(s, cmul(m[i][j], y[j]));
        y[i] = cdiv(s, m[i][i]);
    }
    cplx s = cx(0.0, 0.0);
    for (int i = 0; i < A; i++)
        s = cadd(s, cmul(u[i], y[i]));
    return csub(rr, s);
}


/* kappa = k (1 + j eta) + j omega c as numpy forms it */
static inline cplx kappa_of(double k, double eta, double c, double w)
{
    return cx(k + 0.0 * c, k * eta + w * c);
}

/* R / r^2 at grid point g (global index) and host-grid cell i (cell[t] + h n_f + f) */
static cplx grid_receptance(const Ctx *c, Py_ssize_t g, Py_ssize_t i, const double *k,
                            const double *cc, const double *eta)
{
    int A = c->A;
    Py_ssize_t N = c->N, HG = c->HG;
    cplx comp[MAX_ABS], u[MAX_ABS], v[MAX_ABS], dd[MAX_ABS * MAX_ABS];
    double w = c->omega[g];
    for (int j = 0; j < A; j++) {
        cplx kap = kappa_of(k[j], eta[j], cc[j], w);
        comp[j] = csub(cdiv(cx(1.0, 0.0), kap), cx(c->inv_mass[j * N + g], 0.0));
        u[j] = c->u[j * HG + i];
        v[j] = c->v[j * HG + i];
    }
    for (int q = 0; q < A * A; q++)
        dd[q] = c->dd[q * HG + i];
    return woodbury(A, c->rr[i], u, v, dd, comp);
}

/* |R| at grid point g [m/N], numpy's abs (hypot) */
static double grid_magnitude(const Ctx *c, Py_ssize_t g, Py_ssize_t i, const double *k,
                             const double *cc, const double *eta)
{
    cplx r = grid_receptance(c, g, i, k, cc, eta);
    return hypot(c->r2 * r.re, c->r2 * r.im);
}

/* |R|^2 at grid point g, for the grid scan (its maxima and their order are |R|'s): with one
   or two absorbers the Woodbury form multiplied through by kappa_j (1/Z_j = alpha_j / kappa_j,
   alpha_j = 1 - kappa_j / (omega^2 J_j)), so that a point costs one real division,
       1 absorber:  R = (h_rr den - u0 v0 kappa_0) / den,  den = dd00 kappa_0 + alpha_0,
       2 absorbers: R = h_rr - num / det, with a_0 = dd00 kappa_0 + alpha_0,
                    d_1 = dd11 kappa_1 + alpha_1, P = kappa_0 kappa_1,
                    det = a_0 d_1 - dd01 dd10 P,
                    num = u0 v0 kappa_0 d_1 + u1 v1 kappa_1 a_0 - (u0 dd01 v1 + u1 dd10 v0) P
   (the same R as grid_magnitude's to round-off) */
static double grid_square(const Ctx *c, Py_ssize_t g, Py_ssize_t i, const double *k,
                          const double *cc, const double *eta)
{
    int A = c->A;
    Py_ssize_t N = c->N, HG = c->HG;
    if (A > 2) {
        cplx r = grid_receptance(c, g, i, k, cc, eta);
        double re = c->r2 * r.re, im = c->r2 * r.im;
        return re * re + im * im;
    }
    double w = c->omega[g];
    cplx rr = c->rr[i];
    cplx k0 = kappa_of(k[0], eta[0], cc[0], w);
    double m0 = c->inv_mass[g];
    cplx al0 = cx(1.0 - m0 * k0.re, -m0 * k0.im);
    cplx d00 = c->dd[i];
    cplx a0 = cadd(cmul(d00, k0), al0);
    cplx top, den;
    if (A == 1) {
        const cplx *q = c->pre + i;
        den = a0;
        top = csub(cmul(rr, den), cmul(q[0], k0));
    } else {
        const cplx *q = c->pre + i * 4;
        cplx k1 = kappa_of(k[1], eta[1], cc[1], w);
        double m1 = c->inv_mass[N + g];
        cplx al1 = cx(1.0 - m1 * k1.re, -m1 * k1.im);
        cplx d11 = c->dd[3 * HG + i];
        cplx d1 = cadd(cmul(d11, k1), al1);
        cplx P = cmul(k0, k1);
        den = csub(cmul(a0, d1), cmul(q[3], P));
        cplx num = cadd(cmul(q[0], cmul(k0, d1)), cmul(q[1], cmul(k1, a0)));
        num = csub(num, cmul(q[2], P));
        top = csub(cmul(rr, den), num);
    }
    double t2 = top.re * top.re + top.im * top.im;
    double d2 = den.re * den.re + den.im * den.im;
    return c->r2 * c->r2 * (t2 / d2);
}

/* |R| of host h at log omega x: the modal sum of its own station pairs, then Woodbury */
static double own_host(const Ctx *c, int t, int h, double x, const double *k,
                       const double *cc, const double *eta)
{
    int A = c->A, K = c->K, Q = c->Q, r = h / c->n_s[t];
    Py_ssize_t s = c->scaled_at[t] + h % c->n_s[t];
    double w = exp(x), w2 = w * w;
    cplx hq[1 + MAX_ABS + MAX_ABS * MAX_ABS];
    for (int q = 0; q < Q; q++)
        hq[q] = cx(0.0, 0.0);
    const double *W = c->weights + (Py_ssize_t)r * K * Q;
    for (int m = 0; m < K; m++) {
        cplx qk = cdiv(cx(1.0, 0.0), cx(c->wk2[s * K + m] - w2, c->jd[s * K + m] * w));
        for (int q = 0; q < Q; q++) {
            double wt = W[m * Q + q];
            hq[q] = cadd(hq[q], cx(qk.re * wt, qk.im * wt));
        }
    }
    cplx comp[MAX_ABS];
    for (int j = 0; j < A; j++) {
        cplx kap = kappa_of(k[j], eta[j], cc[j], w);
        comp[j] = csub(cdiv(cx(1.0, 0.0), kap), cx(1.0 / (w2 * c->inertia[j]), 0.0));
    }
    cplx res = woodbury(A, hq[0], hq + 1, hq + 1, hq + 1 + A, comp);
    return hypot(c->r2 * res.re, c->r2 * res.im);
}

/* ---------------------------------------------------------------------------------------- */
/* The peak measure and the objective                                                        */
/* ---------------------------------------------------------------------------------------- */

/* Resonance peak of target t, host h (stack.measures); mag: scratch of the grid's size */
static double peak(const Ctx *c, int t, int h, const double *k, const double *cc,
                   const double *eta, double *mag)
{
    Py_ssize_t a = c->offsets[t], n_f = c->offsets[t + 1] - a;
    Py_ssize_t cell = c->cell[t] + h * n_f; /* the host's first grid cell */
    const double *band = c->inband + cell;
    /* the grid in |R|^2 (its maxima are |R|'s); |R| itself where a value counts */
    double band_sq = 0.0;
    Py_ssize_t band_at = -1;
    int has_nan = 0; /* np.max's NaN; the candidates' comparisons leave NaN out */
    for (Py_ssize_t f = 0; f < n_f; f++) {
        mag[f] = band[f] != 0.0 ? grid_square(c, a + f, cell + f, k, cc, eta) : 0.0;
        if (mag[f] != mag[f])
            has_nan = 1;
        else if (mag[f] > band_sq) {
            band_sq = mag[f];
            band_at = f;
        }
    }
    double band_max = has_nan     ? NAN
                      : band_at < 0 ? 0.0
                                    : grid_magnitude(c, a + band_at, cell + band_at, k, cc, eta);
    /* the CANDIDATES largest interior local maxima */
    double val[CANDIDATES];
    Py_ssize_t at[CANDIDATES];
    int n = 0;
    for (Py_ssize_t f = 1; f < n_f - 1; f++) {
        if (band[f - 1] == 0.0 || band[f] == 0.0 || band[f + 1] == 0.0)
            continue;
        double m = mag[f];
        if (!(m > mag[f - 1] && m >= mag[f + 1]))
            continue;
        if (n < CANDIDATES) {
            val[n] = m;
            at[n++] = f;
        } else {
            int low = 0;
            for (int i = 1; i < CANDIDATES; i++)
                if (val[i] < val[low])
                    low = i;
            if (m > val[low]) {
                val[low] = m;
                at[low] = f;
            }
        }
    }
    double best_all = 0.0;
    int valid = 0;
    double lo = c->lo[c->host_at[t] + h], hi = c->hi[c->host_at[t] + h];
    for (int i = 0; i < n; i++) {
        if (!(val[i] > 0.0))
            continue;
        valid = 1;
        double best = grid_magnitude(c, a + at[i], cell + at[i], k, cc, eta);
        double xc = c->x[a + at[i]], step = c->step[t];
        for (int it = 0; it < REFINE_STEPS; it++) {
            double y[3], ly[3];
            double pts[3] = {xc - step, xc, xc + step};
            double ymax = -INFINITY;
            for (int j = 0; j < 3; j++) {
                double p = clampd(pts[j], lo, hi);
                y[j] = own_host(c, t, h, p, k, cc, eta);
                ly[j] = log(nmax(y[j], 1e-300));
                ymax = j == 0 ? y[j] : nmax(ymax, y[j]);
            }
            best = nmax(best, ymax);
            double curv = ly[0] - 2.0 * ly[1] + ly[2];
            double shift;
            if (curv < 0.0) {
                shift = 0.5 * step * (ly[0] - ly[2]) / curv;
                shift = nmin(nmax(shift, -step), step);
            } else {
                shift = ly[2] > ly[0] ? step : -step;
            }
            xc = clampd(xc + shift, lo, hi);
            step = 0.25 * step;
        }
        best = nmax(best, own_host(c, t, h, xc, k, cc, eta));
        best_all = nmax(best_all, best);
    }
    return valid ? best_all : band_max;
}

/* the design's (k, c, eta) from the free log-parameters z (search.apply_batch) */
static void design_of(const Ctx *c, const double *z, double *k, double *cc, double *eta)
{
    for (int j = 0; j < c->A; j++) {
        k[j] = c->k[j];
        cc[j] = c->c[j];
        eta[j] = c->eta[j];
    }
    for (int f = 0; f < c->n_free; f++) {
        int i = (int)c->free[3 * f];
        double base = c->free[3 * f + 2];
        if (c->free[3 * f + 1] == 0.0) {
            k[i] = base * exp(z[f]);
            eta[i] = 0.0;
        } else {
            cc[i] = base * exp(z[f]);
        }
    }
}

/* the peaks (n_t, n_h) of design z into out */
static void peaks_of(const Ctx *c, const double *z, double *out, double *mag)
{
    double k[MAX_ABS], cc[MAX_ABS], eta[MAX_ABS];
    design_of(c, z, k, cc, eta);
    for (int t = 0; t < c->n_t; t++)
        for (int h = 0; h < c->n_h[t]; h++)
            out[c->host_at[t] + h] = peak(c, t, h, k, cc, eta, mag);
}

static double objective(const Ctx *c, const double *z, double *mag, double *peaks)
{
    peaks_of(c, z, peaks, mag);
    double total = 0.0;
    for (int t = 0; t < c->n_t; t++) {
        double worst = -INFINITY;
        for (int h = 0; h < c->n_h[t]; h++) {
            Py_ssize_t at = c->host_at[t] + h;
            double v = log(peaks[at] / c->reference[at]);
            worst = h == 0 ? v : nmax(worst, v);
        }
        total = total + worst;
    }
    return isfinite(total) ? total : INFINITY;
}

/* ---------------------------------------------------------------------------------------- */
/* Nelder-Mead (simplex.py's nelder_mead, sequential)                                        */
/* ---------------------------------------------------------------------------------------- */

typedef struct {
    const Ctx *c;
    double *mag, *peaks;
    long calls, maxfev;
} Fn;

/* the value at x, counted; 0 when the budget is spent (scipy's _MaxFuncCallError) */
static int evaluate(Fn *fn, const double *x, double *value)
{
    if (fn->calls >= fn->maxfev)
        return 0;
    fn->calls += 1;
    *value = objective(fn->c, x, fn->mag, fn->peaks);
    return 1;
}

/* stable sort of the vertices by value (numpy's argsort of <= 16 values: insertion sort) */
static void sort_simplex(int n, double *sim, double *fsim, double *tmp)
{
    for (int i = 1; i <= n; i++) {
        double f = fsim[i];
        memcpy(tmp, sim + i * n, sizeof(double) * n);
        int j = i - 1;
        while (j >= 0 && fsim[j] > f) {
            fsim[j + 1] = fsim[j];
            memcpy(sim + (j + 1) * n, sim + j * n, sizeof(double) * n);
            j--;
        }
        fsim[j + 1] = f;
        memcpy(sim + (j + 1) * n, tmp, sizeof(double) * n);
    }
}

static inline double clip1(double x, double lo, double hi)
{
    return clampd(x, lo, hi);
}

/* returns 1 converged, 0 budget spent; x_out the best vertex, *fun its value, *nfev */
static int nelder_mead(Fn *fn, int n, double *sim, const double *lower, const double *upper,
                       double xatol, double fatol, double *fsim, double *work)
{
    double *xbar = work, *xr = xbar + n, *xe = xr + n, *xc = xe + n, *tmp = xc + n;
    const double coef[4][2] = {{2.0, -1.0}, {3.0, -2.0}, {1.5, -0.5}, {0.5, 0.5}};
    for (int i = 0; i <= n; i++)
        for (int j = 0; j < n; j++) {
            double s = sim[i * n + j];
            s = s > upper[j] ? 2 * upper[j] - s : s;
            sim[i * n + j] = clip1(s, lower[j], upper[j]);
        }
    for (int i = 0; i <= n; i++)
        fsim[i] = INFINITY;
    for (int i = 0; i <= n; i++)
        if (!evaluate(fn, sim + i * n, &fsim[i]))
            break;
    sort_simplex(n, sim, fsim, tmp);
    while (fn->calls < fn->maxfev) {
        double xs = 0.0, fs = 0.0;
        for (int i = 1; i <= n; i++)
            for (int j = 0; j < n; j++)
                xs = nmax(xs, fabs(sim[i * n + j] - sim[j]));
        for (int i = 1; i <= n; i++)
            fs = nmax(fs, fabs(fsim[0] - fsim[i]));
        if (xs <= xatol && fs <= fatol)
            break;
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int i = 0; i < n; i++)
                s = i == 0 ? sim[j] : s + sim[i * n + j];
            xbar[j] = s / n;
        }
        const double *worst = sim + n * n;
        double *cand[4] = {xr, xe, xc, tmp};
        /* candidates computed lazily, each exactly as simplex.py forms them */
#define CAND(q)                                                                                \
    for (int j = 0; j < n; j++)                                                                \
    cand[q][j] = clip1(coef[q][0] * xbar[j] + coef[q][1] * worst[j], lower[j], upper[j])
        int spent = 0, doshrink = 0;
        double fxr, fxe, fxc;
        CAND(0);
        if (!evaluate(fn, xr, &fxr)) {
            spent = 1;
        } else if (fxr < fsim[0]) {
            CAND(1);
            if (!evaluate(fn, xe, &fxe)) {
                spent = 1;
            } else if (fxe < fxr) {
                memcpy(sim + n * n, xe, sizeof(double) * n);
                fsim[n] = fxe;
            } else {
                memcpy(sim + n * n, xr, sizeof(double) * n);
                fsim[n] = fxr;
            }
        } else if (fxr < fsim[n - 1]) {
            memcpy(sim + n * n, xr, sizeof(double) * n);
            fsim[n] = fxr;
        } else if (fxr < fsim[n]) {
            CAND(2);
            if (!evaluate(fn, xc, &fxc)) {
                spent = 1;
            } else if (fxc <= fxr) {
                memcpy(sim + n * n, xc, sizeof(double) * n);
                fsim[n] = fxc;
            } else {
                doshrink = 1;
            }
        } else {
            double *xcc = xe; /* xe is free here */
            for (int j = 0; j < n; j++)
                xcc[j] = clip1(coef[3][0] * xbar[j] + coef[3][1] * worst[j], lower[j],
                               upper[j]);
            if (!evaluate(fn, xcc, &fxc)) {
                spent = 1;
            } else if (fxc < fsim[n]) {
                memcpy(sim + n * n, xcc, sizeof(double) * n);
                fsim[n] = fxc;
            } else {
                doshrink = 1;
            }
        }
#undef CAND
        if (doshrink && !spent) {
            for (int i = 1; i <= n; i++) {
                for (int j = 0; j < n; j++)
                    sim[i * n + j] = clip1(sim[j] + 0.5 * (sim[i * n + j] - sim[j]), lower[j],
                                           upper[j]);
                if (!evaluate(fn, sim + i * n, &fsim[i]))
                    break;
            }
        }
        sort_simplex(n, sim, fsim, tmp);
    }
    return fn->calls < fn->maxfev;
}

/* ---------------------------------------------------------------------------------------- */
/* Python entry points                                                                       */
/* ---------------------------------------------------------------------------------------- */

static PyObject *py_peaks(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *tuple, *zobj, *oobj;
    if (!PyArg_ParseTuple(args, "OOO:peaks", &tuple, &zobj, &oobj))
        return NULL;
    Ctx c;
    Arr io[2];
    memset(io, 0, sizeof io);
    if (open_ctx(tuple, &c) != 0 || get_buffer(zobj, &io[0], "zs", 0) != 0
        || get_buffer(oobj, &io[1], "out", 1) != 0)
        goto fail;
    Py_ssize_t n_p = length(&io[0]) / c.n_free;
    if (length(&io[0]) != n_p * c.n_free || length(&io[1]) != n_p * c.H) {
        PyErr_SetString(PyExc_ValueError, "peaks: zs (n_p, n_free), out (n_p, hosts)");
        goto fail;
    }
    double *mag = PyMem_RawMalloc(sizeof(double) * (size_t)c.N);
    if (mag == NULL) {
        PyErr_NoMemory();
        goto fail;
    }
    const double *zs = io[0].view.buf;
    double *out = io[1].view.buf;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t p = 0; p < n_p; p++)
        peaks_of(&c, zs + p * c.n_free, out + p * c.H, mag);
    Py_END_ALLOW_THREADS
    PyMem_RawFree(mag);
    release(io, 2);
    close_ctx(&c);
    Py_RETURN_NONE;
fail:
    release(io, 2);
    close_ctx(&c);
    return NULL;
}

static PyObject *py_objectives(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *tuple, *zobj, *oobj;
    if (!PyArg_ParseTuple(args, "OOO:objectives", &tuple, &zobj, &oobj))
        return NULL;
    Ctx c;
    Arr io[2];
    memset(io, 0, sizeof io);
    if (open_ctx(tuple, &c) != 0 || get_buffer(zobj, &io[0], "zs", 0) != 0
        || get_buffer(oobj, &io[1], "out", 1) != 0)
        goto fail;
    Py_ssize_t n_p = length(&io[1]);
    if (length(&io[0]) != n_p * c.n_free) {
        PyErr_SetString(PyExc_ValueError, "objectives: zs (n_p, n_free), out (n_p,)");
        goto fail;
    }
    double *mag = PyMem_RawMalloc(sizeof(double) * (size_t)(c.N + c.H));
    if (mag == NULL) {
        PyErr_NoMemory();
        goto fail;
    }
    const double *zs = io[0].view.buf;
    double *out = io[1].view.buf;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t p = 0; p < n_p; p++)
        out[p] = objective(&c, zs + p * c.n_free, mag, mag + c.N);
    Py_END_ALLOW_THREADS
    PyMem_RawFree(mag);
    release(io, 2);
    close_ctx(&c);
    Py_RETURN_NONE;
fail:
    release(io, 2);
    close_ctx(&c);
    return NULL;
}

static PyObject *py_nelder_mead(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *tuple, *sobj, *lobj, *hobj, *xobj;
    double xatol, fatol;
    long maxfev;
    if (!PyArg_ParseTuple(args, "OOOOddlO:nelder_mead", &tuple, &sobj, &lobj, &hobj, &xatol,
                          &fatol, &maxfev, &xobj))
        return NULL;
    Ctx c;
    Arr io[4];
    memset(io, 0, sizeof io);
    if (open_ctx(tuple, &c) != 0 || get_buffer(sobj, &io[0], "simplex", 1) != 0
        || get_buffer(lobj, &io[1], "lower", 0) != 0
        || get_buffer(hobj, &io[2], "upper", 0) != 0
        || get_buffer(xobj, &io[3], "x_out", 1) != 0)
        goto fail;
    int n = c.n_free;
    if (length(&io[0]) != (Py_ssize_t)(n + 1) * n || length(&io[1]) != n
        || length(&io[2]) != n || length(&io[3]) != n) {
        PyErr_SetString(PyExc_ValueError,
                        "nelder_mead: simplex (n + 1, n), lower, upper, x_out (n,)");
        goto fail;
    }
    double *work = PyMem_RawMalloc(sizeof(double) * (size_t)(c.N + c.H + 6 * n + 1));
    if (work == NULL) {
        PyErr_NoMemory();
        goto fail;
    }
    double *sim = io[0].view.buf, *fsim = work + c.N + c.H;
    Fn fn = {&c, work, work + c.N, 0, maxfev};
    int ok;
    Py_BEGIN_ALLOW_THREADS
    ok = nelder_mead(&fn, n, sim, io[1].view.buf, io[2].view.buf, xatol, fatol, fsim,
                     fsim + n + 1);
    Py_END_ALLOW_THREADS
    double fun = fsim[0];
    for (int i = 1; i <= n; i++)
        fun = fsim[i] < fun ? fsim[i] : fun;
    memcpy(io[3].view.buf, sim, sizeof(double) * n);
    PyMem_RawFree(work);
    release(io, 4);
    close_ctx(&c);
    return Py_BuildValue("dlO", fun, fn.calls, ok ? Py_True : Py_False);
fail:
    release(io, 4);
    close_ctx(&c);
    return NULL;
}

static PyMethodDef METHODS[] = {
    {"peaks", py_peaks, METH_VARARGS,
     "peaks(context, zs, out)\n\nThe resonance peaks (n_p, hosts of every target) [m/N] of the designs of "
     "free log-parameters zs (n_p, n_free) into out (see dvatool.design.optimise.ckernel)."},
    {"objectives", py_objectives, METH_VARARGS,
     "objectives(context, zs, out)\n\nThe objective of each design zs (n_p, n_free) into out "
     "(n_p,)."},
    {"nelder_mead", py_nelder_mead, METH_VARARGS,
     "nelder_mead(context, simplex, lower, upper, xatol, fatol, maxfev, x_out)\n\nBounded "
     "Nelder-Mead from simplex (n + 1, n) (changed in place); the best vertex into x_out; "
     "returns (value, evaluations, converged)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef MODULE = {
    PyModuleDef_HEAD_INIT, "_cpeak",
    "The optimisers' peak objective and Nelder-Mead of dvatool.design.optimise, in C.", -1,
    METHODS};

PyMODINIT_FUNC PyInit__cpeak(void) { return PyModule_Create(&MODULE); }
