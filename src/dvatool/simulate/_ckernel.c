/*
 * dvatool.simulate._ckernel: the ETD2RK time loop of dvatool.simulate.kernel, in C.
 *
 * The same scheme, the same operations in the same order as kernel.py's _run / _residual /
 * _table_force (Cox & Matthews, J. Comput. Phys. 176, 2002, Eq. 22):
 *
 *     a       = Phi z_n + P1 u(z_n, t_n)
 *     z_{n+1} = a + P2 (u(a, t_{n+1}) - u(z_n, t_n))
 *
 * u is the creep law's departure from its linearisation at each contact, read from a table
 * (cubic Hermite in creepage, linear in normal load). Built at install time when a C compiler
 * is there (setup.py, optional); kernel.py falls back to numba, then to plain Python, without
 * it. Arrays come in through the buffer protocol (C-contiguous float64, checked here), so the
 * module needs neither numpy's headers to build nor numba to run. The loop releases the GIL.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

typedef struct {
    Py_buffer view;
    int held;
} Arr;

static void release(Arr *arrays, int n)
{
    for (int i = 0; i < n; i++) {
        if (arrays[i].held) {
            PyBuffer_Release(&arrays[i].view);
            arrays[i].held = 0;
        }
    }
}

/* A C-contiguous float64 buffer of ndim dimensions (writable if asked). */
static int get_array(PyObject *obj, Arr *arr, const char *name, int ndim, int writable)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, &arr->view, flags) != 0) {
        PyErr_Format(PyExc_TypeError, "%s: a C-contiguous%s float64 array is needed", name,
                     writable ? " writable" : "");
        return -1;
    }
    arr->held = 1;
    const char *fmt = arr->view.format;
    if (arr->view.itemsize != 8 || fmt == NULL || !(strcmp(fmt, "d") == 0 || strcmp(fmt, "<d") == 0
                                                   || strcmp(fmt, "=d") == 0)) {
        PyErr_Format(PyExc_TypeError, "%s: float64 expected (format %s)", name,
                     fmt ? fmt : "?");
        return -1;
    }
    if (arr->view.ndim != ndim) {
        PyErr_Format(PyExc_ValueError, "%s: %d dimension(s) expected, got %d", name, ndim,
                     arr->view.ndim);
        return -1;
    }
    return 0;
}

static Py_ssize_t dim(Arr *a, int i) { return a->view.shape[i]; }
static double *data(Arr *a) { return (double *)a->view.buf; }

typedef struct {
    Py_ssize_t n_z, n_c, n_load, n_nu;
    const double *velocity_map, *creepage, *radius, *load, *shaker_gain, *load0, *dload;
    const double *force, *slope, *force_ss, *beta, *input_scale, *load_map, *load_slope;
    double speed, nu0, dnu;
    int has_load_map;
    Py_ssize_t n_u;
} Params;

/* The table cell of grid coordinate s on n points, clamped to the table's ends as kernel.py
 * does (below: cell 0 at its start; above: the last cell at its end); *frac = s - cell. */
static Py_ssize_t cell(double s, Py_ssize_t n, double *frac)
{
    double f = floor(s);
    Py_ssize_t i;
    if (f < 0.0) {
        i = 0;
        s = 0.0;
    } else if (f > (double)(n - 2)) {
        i = n - 2;
        s = (double)(n - 1);
    } else {
        i = (Py_ssize_t)f;
    }
    *frac = s - (double)i;
    return i;
}

/* Creep force from the table at one point: cubic Hermite in nu, linear in load. [N] */
static double table_force(double nu, double load, double nu0, double dnu, double load0,
                          double dload, const double *force, const double *slope,
                          Py_ssize_t n_load, Py_ssize_t n_nu)
{
    double s = (nu - nu0) / dnu;
    double p = (load - load0) / dload;
    if (isnan(s) || isnan(p)) return NAN;
    double t, w;
    Py_ssize_t i = cell(s, n_nu, &t), j = cell(p, n_load, &w);
    double t2 = t * t;
    double t3 = t2 * t;
    double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    double h10 = t3 - 2.0 * t2 + t;
    double h01 = -2.0 * t3 + 3.0 * t2;
    double h11 = t3 - t2;
    const double *f0 = force + j * n_nu, *f1 = force + (j + 1) * n_nu;
    const double *s0 = slope + j * n_nu, *s1 = slope + (j + 1) * n_nu;
    double f_lo = h00 * f0[i] + h10 * dnu * s0[i] + h01 * f0[i + 1] + h11 * dnu * s0[i + 1];
    double f_hi = h00 * f1[i] + h10 * dnu * s1[i] + h01 * f1[i + 1] + h11 * dnu * s1[i + 1];
    return (1.0 - w) * f_lo + w * f_hi;
}

/* Creep law minus its linearisation at each contact (the nonlinear input u). With vertical
 * bending the load also follows the state (load_map; its force's slope load_slope is in the
 * linear part) and the last input (n_u = n_c + 1) is the shaker force itself. */
static void residual(const double *z, Py_ssize_t k, const double *shaker, double *u,
                     const Params *p)
{
    for (Py_ssize_t c = 0; c < p->n_c; c++) {
        const double *row = p->velocity_map + c * p->n_z;
        double vel = 0.0;
        for (Py_ssize_t i = 0; i < p->n_z; i++) vel += row[i] * z[i];
        double nu = p->creepage[c] + p->radius[c] * vel / p->speed;
        double load = p->load[c] + p->shaker_gain[c] * shaker[k];
        double lin = p->force_ss[c] + p->beta[c] * p->radius[c] * vel / p->speed;
        if (p->has_load_map) {
            const double *lrow = p->load_map + c * p->n_z;
            double d_load = 0.0;
            for (Py_ssize_t i = 0; i < p->n_z; i++) d_load += lrow[i] * z[i];
            load = load + d_load;
            lin = lin + p->load_slope[c] * d_load;
        }
        double f = table_force(nu, load, p->nu0, p->dnu, p->load0[c], p->dload[c],
                               p->force + c * p->n_load * p->n_nu,
                               p->slope + c * p->n_load * p->n_nu, p->n_load, p->n_nu);
        u[c] = p->input_scale[c] * (f - lin);
    }
    if (p->n_u > p->n_c) u[p->n_c] = shaker[k];
}

/* y = m x + b u  (m: n x n, b: n x n_c, row-major) */
static void affine(const double *m, const double *x, const double *b, const double *u,
                   double *y, Py_ssize_t n, Py_ssize_t n_c)
{
    for (Py_ssize_t i = 0; i < n; i++) {
        const double *mi = m + i * n, *bi = b + i * n_c;
        double acc = 0.0;
        for (Py_ssize_t j = 0; j < n; j++) acc += mi[j] * x[j];
        double add = 0.0;
        for (Py_ssize_t c = 0; c < n_c; c++) add += bi[c] * u[c];
        y[i] = acc + add;
    }
}

enum {
    Z_IN, SHAKER, OUT, PHI, P1, P2, Z_OUT, VELOCITY_MAP, CREEPAGE, RADIUS, LOAD, SHAKER_GAIN,
    LOAD0, DLOAD, FORCE, SLOPE, FORCE_SS, BETA, INPUT_SCALE, LOAD_MAP, LOAD_SLOPE, N_ARRAYS
};

static const char *NAMES[N_ARRAYS] = {
    "z", "shaker", "out", "phi", "p1", "p2", "z_out", "velocity_map", "creepage", "radius",
    "load", "shaker_gain", "load0", "dload", "force", "slope", "force_ss", "beta",
    "input_scale", "load_map", "load_slope"};
static const int NDIM[N_ARRAYS] = {1, 1, 2, 2, 2, 2, 1, 2, 1, 1, 1, 1, 1, 1, 3, 3, 1, 1, 1, 2, 1};

static PyObject *run(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *obj[N_ARRAYS];
    Py_ssize_t stride;
    double speed, nu0, dnu;
    int has_load_map;
    if (!PyArg_ParseTuple(args, "OOnOOOOOOOOdOOOdOdOOOOOOOi:run", &obj[Z_IN], &obj[SHAKER],
                          &stride, &obj[OUT], &obj[PHI], &obj[P1], &obj[P2], &obj[Z_OUT],
                          &obj[VELOCITY_MAP], &obj[CREEPAGE], &obj[RADIUS], &speed, &obj[LOAD],
                          &obj[SHAKER_GAIN], &obj[LOAD0], &nu0, &obj[DLOAD], &dnu, &obj[FORCE],
                          &obj[SLOPE], &obj[FORCE_SS], &obj[BETA], &obj[INPUT_SCALE],
                          &obj[LOAD_MAP], &obj[LOAD_SLOPE], &has_load_map))
        return NULL;
    Arr a[N_ARRAYS];
    memset(a, 0, sizeof a);
    for (int i = 0; i < N_ARRAYS; i++) {
        int writable = (i == OUT || i == Z_OUT);
        if (get_array(obj[i], &a[i], NAMES[i], NDIM[i], writable) != 0) {
            release(a, N_ARRAYS);
            return NULL;
        }
    }
    Py_ssize_t n_z = dim(&a[Z_IN], 0), n_c = dim(&a[RADIUS], 0);
    Py_ssize_t n_t = dim(&a[SHAKER], 0), n_load = dim(&a[FORCE], 1), n_nu = dim(&a[FORCE], 2);
    Py_ssize_t n_steps = n_t - 1;
    Py_ssize_t n_u = dim(&a[P1], 1);
    int ok = stride >= 1 && n_t >= 1 && n_load >= 2 && n_nu >= 2 && dim(&a[Z_OUT], 0) == n_z
             && dim(&a[OUT], 1) == n_z && dim(&a[OUT], 0) >= n_steps / stride + 1
             && dim(&a[PHI], 0) == n_z && dim(&a[PHI], 1) == n_z && dim(&a[P1], 0) == n_z
             && (n_u == n_c || n_u == n_c + 1) && dim(&a[P2], 0) == n_z
             && dim(&a[P2], 1) == n_u && dim(&a[LOAD_MAP], 0) == n_c
             && dim(&a[LOAD_MAP], 1) == n_z
             && dim(&a[VELOCITY_MAP], 0) == n_c && dim(&a[VELOCITY_MAP], 1) == n_z
             && dim(&a[FORCE], 0) == n_c && dim(&a[SLOPE], 0) == n_c
             && dim(&a[SLOPE], 1) == n_load && dim(&a[SLOPE], 2) == n_nu;
    int per_contact[] = {CREEPAGE, LOAD,     SHAKER_GAIN, LOAD0,      DLOAD,
                         FORCE_SS, BETA,     INPUT_SCALE, LOAD_SLOPE};
    for (size_t i = 0; ok && i < sizeof per_contact / sizeof *per_contact; i++)
        ok = dim(&a[per_contact[i]], 0) == n_c;
    if (!ok) {
        release(a, N_ARRAYS);
        PyErr_SetString(PyExc_ValueError, "run: array shapes do not match (see kernel.py)");
        return NULL;
    }
    Params p = {n_z, n_c, n_load, n_nu, data(&a[VELOCITY_MAP]), data(&a[CREEPAGE]),
                data(&a[RADIUS]), data(&a[LOAD]), data(&a[SHAKER_GAIN]), data(&a[LOAD0]),
                data(&a[DLOAD]), data(&a[FORCE]), data(&a[SLOPE]), data(&a[FORCE_SS]),
                data(&a[BETA]), data(&a[INPUT_SCALE]), data(&a[LOAD_MAP]),
                data(&a[LOAD_SLOPE]), speed, nu0, dnu, has_load_map, n_u};
    double *work = PyMem_RawMalloc(sizeof(double) * (size_t)(2 * n_z + 3 * n_u + 1));
    if (work == NULL) {
        release(a, N_ARRAYS);
        return PyErr_NoMemory();
    }
    double *z = work, *av = work + n_z, *u0 = av + n_z, *u1 = u0 + n_u, *du = u1 + n_u;
    const double *shaker = data(&a[SHAKER]), *phi = data(&a[PHI]);
    const double *p1 = data(&a[P1]), *p2 = data(&a[P2]);
    double *out = data(&a[OUT]);
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < n_z; i++) z[i] = data(&a[Z_IN])[i];
    for (Py_ssize_t i = 0; i < n_z; i++) out[i] = z[i];
    Py_ssize_t row = 0;
    for (Py_ssize_t k = 0; k < n_steps; k++) {
        residual(z, k, shaker, u0, &p);
        affine(phi, z, p1, u0, av, n_z, n_u);
        residual(av, k + 1, shaker, u1, &p);
        for (Py_ssize_t c = 0; c < n_u; c++) du[c] = u1[c] - u0[c];
        for (Py_ssize_t i = 0; i < n_z; i++) {
            const double *p2i = p2 + i * n_u;
            double add = 0.0;
            for (Py_ssize_t c = 0; c < n_u; c++) add += p2i[c] * du[c];
            z[i] = av[i] + add;
        }
        if ((k + 1) % stride == 0) {
            row += 1;
            for (Py_ssize_t i = 0; i < n_z; i++) out[row * n_z + i] = z[i];
        }
    }
    for (Py_ssize_t i = 0; i < n_z; i++) data(&a[Z_OUT])[i] = z[i];
    Py_END_ALLOW_THREADS
    PyMem_RawFree(work);
    release(a, N_ARRAYS);
    Py_RETURN_NONE;
}

static PyMethodDef METHODS[] = {
    {"run", run, METH_VARARGS,
     "run(z, shaker, stride, out, phi, p1, p2, z_out, velocity_map, creepage, radius, speed, "
     "load, shaker_gain, load0, nu0, dload, dnu, force, slope, force_ss, beta, input_scale, "
     "load_map, load_slope, has_load_map)\n\n"
     "Advance z over len(shaker) - 1 ETD2RK steps; every stride-th state into out (row 0 = z), "
     "the final state into z_out. Float64 C-contiguous arrays (see dvatool.simulate.kernel)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef MODULE = {PyModuleDef_HEAD_INIT, "_ckernel",
                                    "The ETD2RK loop of dvatool.simulate.kernel, in C.", -1,
                                    METHODS};

PyMODINIT_FUNC PyInit__ckernel(void) { return PyModule_Create(&MODULE); }
