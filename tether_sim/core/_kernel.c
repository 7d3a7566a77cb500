/* Compiled step kernels of the formation dynamics (tether_sim/core/formation.py).
 *
 * The same equations as the numpy reference, loop by loop: point-mass gravity (eq 5.47), J2
 * in the textbook or the printed eq 6.5 form, tether tension of every model of tethers.py
 * (eqs 5.48-5.52, 5.80, both damper laws, one model per tether), thrust held over the call,
 * and the classical RK4 step over a whole control interval. Arithmetic follows the
 * reference's order of operations where it costs nothing, so the two agree to a few ulp per
 * step (test/test_kernel_agreement.py); compiled with -ffp-contract=off so no FMA changes a
 * result between machines.
 *
 * Arrays cross the boundary through the buffer protocol (C-contiguous float64, bool for the
 * slack flags), so the module needs no numpy headers. A FormationKernel holds a copy of the
 * parameters fixed for a run (masses, pairs, models, stiffness, damping, gravity); the state,
 * unstretched lengths and thrust are passed at each call. How to add a force term:
 * docs/architecture.md, "Compiled kernels".
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

enum { MODEL_NONE = 0, MODEL_TENSION_ONLY = 1, MODEL_FULL_SPRING = 2, MODEL_QUADRATIC = 3 };
enum { J2_NONE = 0, J2_TEXTBOOK = 1, J2_SEED_EQ_6_5 = 2 };
enum { HEALTHY = 0, NON_FINITE = 1, OVERSTRETCHED = 2 };

typedef struct {
    PyObject_HEAD
    Py_ssize_t batch, n, t;      /* scenarios B, bodies N, tethers T */
    double *mass;                /* (B, N) m */
    int64_t *pairs;              /* (T, 2) */
    unsigned char *model;        /* (T,) MODEL_* */
    double *stiffness, *damping; /* (B, T) */
    int seed_damper, j2_form;
    double mu, j2_coef;          /* j2_coef = -3/2 J2 mu Re^2, as gravity.py groups it */
    double *work;                /* RK4 stages and tether scratch of one scenario */
} FormationKernel;

/* ---- the physics --------------------------------------------------------------------- */

/* Tension of tether t for length L, rate, unstretched length rho_o (tethers.py). */
static inline double tension(const FormationKernel *K, Py_ssize_t b, Py_ssize_t t,
                             double L, double rate, double rho_o)
{
    int m = K->model[t];
    if (m == MODEL_NONE)
        return 0.0;
    double k = K->stiffness[b * K->t + t], c = K->damping[b * K->t + t];
    double s = L - rho_o;
    double spring = m == MODEL_QUADRATIC ? k * s * s : k * s;
    if (K->seed_damper) {             /* listing F.3: damping scaled by (rho / 1 km)^2 */
        double l_km = L * 1e-3;
        c = c * (l_km * l_km);
    }
    if (m == MODEL_FULL_SPRING)
        return spring + c * rate;
    if (!(s >= 0.0))                  /* slack: no spring, no damper (eqs 5.48-5.49) */
        return 0.0;
    return spring + c * (rate < 0.0 ? 0.0 : rate);   /* the damper only pulls (eq 5.49) */
}

/* Tether kinematics of state y (2, N, 3) into length, rate, tension (T,) and, if given,
 * the tether vectors (T, 3); also the force on each body from its tethers, summed in tether
 * order (the reference's matmul with the 0/+-1 incidence matrix). */
static void tethers(const FormationKernel *K, Py_ssize_t b, const double *y, const double *rho_o,
                    double *length, double *rate, double *tens, double *vec, double *tacc)
{
    const double *r = y, *v = y + 3 * K->n;
    if (tacc)
        memset(tacc, 0, sizeof(double) * 3 * K->n);
    for (Py_ssize_t t = 0; t < K->t; t++) {
        int64_t i = K->pairs[2 * t], j = K->pairs[2 * t + 1];
        double d0 = r[3 * j] - r[3 * i], d1 = r[3 * j + 1] - r[3 * i + 1], d2 = r[3 * j + 2] - r[3 * i + 2];
        double w0 = v[3 * j] - v[3 * i], w1 = v[3 * j + 1] - v[3 * i + 1], w2 = v[3 * j + 2] - v[3 * i + 2];
        double L = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        double rt = (d0 * w0 + d1 * w1 + d2 * w2) / L;
        double tau = tension(K, b, t, L, rt, rho_o[t]);
        if (length) { length[t] = L; rate[t] = rt; tens[t] = tau; }
        if (vec) { vec[3 * t] = d0; vec[3 * t + 1] = d1; vec[3 * t + 2] = d2; }
        if (tacc) {   /* tau pulls i toward j: F_i = +tau u_ij, F_j = -tau u_ij */
            double g = tau / L, f0 = d0 * g, f1 = d1 * g, f2 = d2 * g;
            tacc[3 * i] += f0; tacc[3 * i + 1] += f1; tacc[3 * i + 2] += f2;
            tacc[3 * j] -= f0; tacc[3 * j + 1] -= f1; tacc[3 * j + 2] -= f2;
        }
    }
}

/* dy/dt of one scenario: y, dy (2, N, 3); thrust (N, 3) or NULL; tacc scratch (N, 3). The
 * terms are added in the reference's order: point mass, J2, tethers, thrust. */
static void derivative(const FormationKernel *K, Py_ssize_t b, const double *y, const double *rho_o,
                       const double *thrust, double *dy, double *tacc)
{
    Py_ssize_t n = K->n;
    const double *r = y, *m = K->mass + b * n;
    memcpy(dy, y + 3 * n, sizeof(double) * 3 * n);          /* dR/dt = V */
    double *a = dy + 3 * n;
    for (Py_ssize_t i = 0; i < n; i++) {
        double x = r[3 * i], yy = r[3 * i + 1], z = r[3 * i + 2];
        double r2 = x * x + yy * yy + z * z;
        double f = -K->mu / (r2 * sqrt(r2));                 /* eq 5.47 */
        a[3 * i] = x * f; a[3 * i + 1] = yy * f; a[3 * i + 2] = z * f;
        if (K->j2_form == J2_TEXTBOOK) {
            double z2_r2 = z * z / r2;
            double g = K->j2_coef / (r2 * r2 * sqrt(r2));
            double e = 1.0 - 5.0 * z2_r2;
            a[3 * i] += x * g * e; a[3 * i + 1] += yy * g * e; a[3 * i + 2] += z * g * (3.0 - 5.0 * z2_r2);
        } else if (K->j2_form == J2_SEED_EQ_6_5) {          /* eq 6.5 as printed, z / r^2 in km */
            double g = K->j2_coef / (r2 * r2 * sqrt(r2)) * (1.0 - (z / 1e3) / (r2 / 1e6));
            a[3 * i] += x * g; a[3 * i + 1] += yy * g; a[3 * i + 2] += z * g;
        }
    }
    if (K->t) {
        tethers(K, b, y, rho_o, NULL, NULL, NULL, NULL, tacc);
        for (Py_ssize_t i = 0; i < n; i++)
            for (int c = 0; c < 3; c++)
                a[3 * i + c] += tacc[3 * i + c] / m[i];
    }
    if (thrust)
        for (Py_ssize_t i = 0; i < n; i++)
            for (int c = 0; c < 3; c++)
                a[3 * i + c] += thrust[3 * i + c] / m[i];
}

/* `substeps` RK4 steps of size h for scenario b, y0 -> y1 (2, N, 3), integrators.rk4_step's
 * arithmetic: y + h/6 (k1 + 2 (k2 + k3) + k4). */
static void rk4(const FormationKernel *K, Py_ssize_t b, const double *y0, const double *rho_o,
                const double *thrust, double h, long substeps, double *y1)
{
    Py_ssize_t m = 6 * K->n;
    double *k1 = K->work, *s = k1 + m, *k = s + m, *ys = k + m, *tacc = ys + m;
    double half = 0.5 * h, sixth = h / 6.0;
    if (y1 != y0)
        memcpy(y1, y0, sizeof(double) * m);
    for (long step = 0; step < substeps; step++) {
        derivative(K, b, y1, rho_o, thrust, k1, tacc);
        for (Py_ssize_t q = 0; q < m; q++) ys[q] = y1[q] + half * k1[q];
        derivative(K, b, ys, rho_o, thrust, s, tacc);
        for (Py_ssize_t q = 0; q < m; q++) ys[q] = y1[q] + half * s[q];
        derivative(K, b, ys, rho_o, thrust, k, tacc);
        for (Py_ssize_t q = 0; q < m; q++) { s[q] += k[q]; ys[q] = y1[q] + h * k[q]; }
        derivative(K, b, ys, rho_o, thrust, k, tacc);
        for (Py_ssize_t q = 0; q < m; q++) y1[q] = y1[q] + sixth * (k1[q] + 2.0 * s[q] + k[q]);
    }
}

/* Thrusters as half-springs (eq 6.3) at positions p (N, 3): a tether with rho_ij < rho_o - Q_d
 * pushes its bodies apart along r_ij = R_j - R_i with F_t each; out (N, 3) gets each body's sum
 * over its tethers, in tether order. The same operations as the law's numpy reference
 * (tether_control/laws/half_spring.py), in the same order, so both give the same bits. If
 * inv_mass is given, it receives 1/m_i + 1/m_j of each firing tether, in tether order (the
 * listing's delta-V bookkeeping, fidelity.SeedStageCount). Returns how many tethers fire. */
static Py_ssize_t half_spring_thrust(const double *p, const int64_t *pairs, Py_ssize_t n, Py_ssize_t m,
                                     const double *length, const double *rho_o, double deadband,
                                     double thrust, double *out, const double *mass, double *inv_mass)
{
    Py_ssize_t fired = 0;
    memset(out, 0, sizeof(double) * 3 * n);
    for (Py_ssize_t t = 0; t < m; t++) {
        if (!(length[t] < rho_o[t] - deadband)) continue;
        int64_t i = pairs[2 * t], j = pairs[2 * t + 1];
        if (inv_mass) inv_mass[fired] = 1.0 / mass[i] + 1.0 / mass[j];
        fired++;
        const double *a = p + 3 * i, *b = p + 3 * j;
        double r0 = b[0] - a[0], r1 = b[1] - a[1], r2 = b[2] - a[2];
        double norm = sqrt(r0 * r0 + r1 * r1 + r2 * r2);
        double f[3] = {thrust * (r0 / norm), thrust * (r1 / norm), thrust * (r2 / norm)};
        double *oi = out + 3 * i, *oj = out + 3 * j;
        for (int k = 0; k < 3; k++) {
            oi[k] -= f[k];
            oj[k] += f[k];
        }
    }
    return fired;
}

/* numpy's sum of a contiguous float64 array (pairwise, 8 accumulators, blocks of 128), so a
 * sum taken here has the bits np.sum gives the same numbers. */
static double numpy_sum(const double *a, Py_ssize_t n)
{
    if (n < 8) {
        double res = 0.0;
        for (Py_ssize_t i = 0; i < n; i++) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8];
        Py_ssize_t i;
        for (int j = 0; j < 8; j++) r[j] = a[j];
        for (i = 8; i < n - (n % 8); i += 8)
            for (int j = 0; j < 8; j++) r[j] += a[i + j];
        double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) res += a[i];
        return res;
    }
    Py_ssize_t n2 = n / 2;
    n2 -= n2 % 8;
    return numpy_sum(a, n2) + numpy_sum(a + n2, n - n2);
}

/* `substeps` RK4 steps of scenario 0 with the half-spring law evaluated on every stage's own
 * state, as FormationSimulation._stage_interval does in Python with one ThrusterHalfSpring
 * (listing F.3 fired its thrusters inside its equations of motion): the stage's tether lengths,
 * its thrust, the derivative with that thrust (none when it is all zero), and mean (N, 3) +=
 * the RK4 weight / substeps times it. counts[0] += firing tethers summed over the stages;
 * counts[1] += F_t * (sum over the firing tethers of 1/m_i + 1/m_j) * dt per stage, in that
 * order (fidelity.SeedStageCount). The same operations as the Python path, so the same bits. */
static void rk4_half_spring(const FormationKernel *K, double *y1, const double *rho_o, double h,
                            long substeps, double deadband, double thrust, double *mean, double dt,
                            double *counts)
{
    Py_ssize_t n = K->n, m = 6 * n;
    double *k1 = K->work, *s = k1 + m, *k = s + m, *ys = k + m, *tacc = ys + m;
    double *len = tacc + 3 * n, *rate = len + K->t, *tens = rate + K->t, *th = tens + K->t;
    double *inv = th + 3 * n;
    static const double weight[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};   /* integrators.RK4_WEIGHTS */
    double half = 0.5 * h, sixth = h / 6.0, per_substep = 1.0 / substeps;
    for (long step = 0; step < substeps; step++) {
        for (int stage = 0; stage < 4; stage++) {
            const double *y = y1;
            double *dy = stage == 0 ? k1 : stage == 1 ? s : k;
            if (stage > 0) {
                const double *prev = stage == 1 ? k1 : stage == 2 ? s : k;
                double c = stage == 3 ? h : half;
                for (Py_ssize_t q = 0; q < m; q++) ys[q] = y1[q] + c * prev[q];
                y = ys;
            }
            tethers(K, 0, y, rho_o, len, rate, tens, NULL, NULL);
            Py_ssize_t fired = half_spring_thrust(y, K->pairs, n, K->t, len, rho_o, deadband, thrust, th,
                                                  K->mass, inv);
            int any = 0;
            for (Py_ssize_t q = 0; q < 3 * n; q++) any |= th[q] != 0.0;
            if (fired) {
                counts[0] += (double)fired;
                counts[1] += thrust * numpy_sum(inv, fired) * dt;
            }
            if (stage == 2) {   /* k2 is in s: keep it, k3 goes to k and s becomes k2 + k3 */
                derivative(K, 0, y, rho_o, any ? th : NULL, k, tacc);
                for (Py_ssize_t q = 0; q < m; q++) s[q] += k[q];
            } else {
                derivative(K, 0, y, rho_o, any ? th : NULL, dy, tacc);
            }
            double w = weight[stage] * per_substep;
            for (Py_ssize_t q = 0; q < 3 * n; q++) mean[q] += w * th[q];
        }
        for (Py_ssize_t q = 0; q < m; q++) y1[q] = y1[q] + sixth * (k1[q] + 2.0 * s[q] + k[q]);
    }
}

/* ---- buffers --------------------------------------------------------------------------- */

/* A C-contiguous buffer of `count` items of format `fmt` ("d" or "?"), or None if allowed. */
static int get_array(PyObject *obj, Py_buffer *view, const char *fmt, Py_ssize_t count,
                     int writable, int none_ok, const char *name)
{
    view->obj = NULL;
    if (obj == Py_None && none_ok)
        return 0;
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) < 0)
        return -1;
    const char *f = view->format ? view->format : "B";
    if (*f == '=' || *f == '<' || *f == '@') f++;
    Py_ssize_t item = *fmt == 'd' ? 8 : 1;
    if (strcmp(f, fmt) != 0 || view->itemsize != item || view->len != count * item) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd C-contiguous items of format '%s', got %zd "
                     "bytes of format '%s'", name, count, fmt, view->len, f);
        PyBuffer_Release(view);
        view->obj = NULL;
        return -1;
    }
    return 0;
}

static void release(Py_buffer *views, int n)
{
    for (int i = 0; i < n; i++)
        if (views[i].obj)
            PyBuffer_Release(&views[i]);
}

static double *data(Py_buffer *v) { return v->obj ? (double *)v->buf : NULL; }

/* ---- the Python type --------------------------------------------------------------------- */

static void kernel_free(FormationKernel *K)
{
    PyMem_Free(K->mass); PyMem_Free(K->pairs); PyMem_Free(K->model);
    PyMem_Free(K->stiffness); PyMem_Free(K->damping); PyMem_Free(K->work);
    Py_TYPE(K)->tp_free((PyObject *)K);
}

static PyObject *kernel_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    static char *names[] = {"masses", "pairs", "models", "stiffness", "damping", "seed_damper",
                            "j2_form", "mu", "j2_coef", NULL};
    PyObject *om, *op, *ok, *oc;
    Py_buffer models;
    int seed, j2form;
    double mu, j2coef;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOy*OOpidd", names, &om, &op, &models, &ok, &oc,
                                     &seed, &j2form, &mu, &j2coef))
        return NULL;
    FormationKernel *K = (FormationKernel *)type->tp_alloc(type, 0);
    Py_buffer v[4] = {{0}};
    if (!K) { PyBuffer_Release(&models); return NULL; }
    K->t = models.len;
    K->seed_damper = seed; K->j2_form = j2form; K->mu = mu; K->j2_coef = j2coef;
    if (PyObject_GetBuffer(om, &v[0], PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) goto fail;
    if (v[0].ndim != 2 || v[0].itemsize != 8) {
        PyErr_SetString(PyExc_ValueError, "masses: expected a (B, N) float64 array");
        goto fail;
    }
    K->batch = v[0].shape[0]; K->n = v[0].shape[1];
    if (PyObject_GetBuffer(op, &v[1], PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) goto fail;
    if (v[1].itemsize != 8 || v[1].len != 16 * K->t || !v[1].format || !strpbrk(v[1].format, "lq")) {
        PyErr_Format(PyExc_ValueError, "pairs: expected a (%zd, 2) int64 array", K->t);
        goto fail;
    }
    if (get_array(ok, &v[2], "d", K->batch * K->t, 0, 0, "stiffness") < 0) goto fail;
    if (get_array(oc, &v[3], "d", K->batch * K->t, 0, 0, "damping") < 0) goto fail;
    Py_ssize_t bn = K->batch * K->n, bt = K->batch * K->t;
    K->mass = PyMem_Malloc(sizeof(double) * (bn ? bn : 1));
    K->pairs = PyMem_Malloc(sizeof(int64_t) * (2 * K->t + 1));
    K->model = PyMem_Malloc(K->t + 1);
    K->stiffness = PyMem_Malloc(sizeof(double) * (bt + 1));
    K->damping = PyMem_Malloc(sizeof(double) * (bt + 1));
    K->work = PyMem_Malloc(sizeof(double) * (30 * K->n + 4 * K->t + 1));   /* rk4_half_spring's layout */
    if (!K->mass || !K->pairs || !K->model || !K->stiffness || !K->damping || !K->work) {
        PyErr_NoMemory();
        goto fail;
    }
    memcpy(K->mass, v[0].buf, sizeof(double) * bn);
    memcpy(K->pairs, v[1].buf, sizeof(int64_t) * 2 * K->t);
    memcpy(K->model, models.buf, K->t);
    memcpy(K->stiffness, v[2].buf, sizeof(double) * bt);
    memcpy(K->damping, v[3].buf, sizeof(double) * bt);
    for (Py_ssize_t q = 0; q < 2 * K->t; q++)
        if (K->pairs[q] < 0 || K->pairs[q] >= K->n) {
            PyErr_Format(PyExc_ValueError, "pairs: body index %lld out of range for %zd bodies",
                         (long long)K->pairs[q], K->n);
            goto fail;
        }
    for (Py_ssize_t q = 0; q < K->t; q++)
        if (K->model[q] > MODEL_QUADRATIC) {
            PyErr_Format(PyExc_ValueError, "models: unknown model code %d", K->model[q]);
            goto fail;
        }
    release(v, 4);
    PyBuffer_Release(&models);
    return (PyObject *)K;
fail:
    release(v, 4);
    PyBuffer_Release(&models);
    Py_DECREF(K);
    return NULL;
}

static int check_args(Py_ssize_t nargs, Py_ssize_t want, const char *name)
{
    if (nargs != want) {
        PyErr_Format(PyExc_TypeError, "%s takes %zd arguments, %zd given", name, want, nargs);
        return -1;
    }
    return 0;
}

/* derivative(y, rho_o, thrust | None, out): dy/dt of the whole batch into out (B, 2, N, 3). */
static PyObject *kernel_derivative(FormationKernel *K, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 4, "derivative") < 0) return NULL;
    Py_ssize_t m = 6 * K->n;
    Py_buffer v[4];
    memset(v, 0, sizeof v);
    if (get_array(args[0], &v[0], "d", K->batch * m, 0, 0, "y") < 0 ||
        get_array(args[1], &v[1], "d", K->batch * K->t, 0, 0, "rho_o") < 0 ||
        get_array(args[2], &v[2], "d", K->batch * 3 * K->n, 0, 1, "thrust") < 0 ||
        get_array(args[3], &v[3], "d", K->batch * m, 1, 0, "out") < 0) {
        release(v, 4);
        return NULL;
    }
    const double *th = data(&v[2]);
    for (Py_ssize_t b = 0; b < K->batch; b++)
        derivative(K, b, data(&v[0]) + b * m, data(&v[1]) + b * K->t, th ? th + b * 3 * K->n : NULL,
                   data(&v[3]) + b * m, K->work + 4 * m);
    release(v, 4);
    Py_RETURN_NONE;
}

/* tethers(y, rho_o, vector | None, length, rate, tension): eqs 5.50-5.52 for the batch. */
static PyObject *kernel_tethers(FormationKernel *K, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 6, "tethers") < 0) return NULL;
    Py_ssize_t m = 6 * K->n, bt = K->batch * K->t;
    Py_buffer v[6];
    memset(v, 0, sizeof v);
    if (get_array(args[0], &v[0], "d", K->batch * m, 0, 0, "y") < 0 ||
        get_array(args[1], &v[1], "d", bt, 0, 0, "rho_o") < 0 ||
        get_array(args[2], &v[2], "d", 3 * bt, 1, 1, "vector") < 0 ||
        get_array(args[3], &v[3], "d", bt, 1, 0, "length") < 0 ||
        get_array(args[4], &v[4], "d", bt, 1, 0, "rate") < 0 ||
        get_array(args[5], &v[5], "d", bt, 1, 0, "tension") < 0) {
        release(v, 6);
        return NULL;
    }
    double *vec = data(&v[2]);
    for (Py_ssize_t b = 0; b < K->batch; b++) {
        Py_ssize_t o = b * K->t;
        tethers(K, b, data(&v[0]) + b * m, data(&v[1]) + o, data(&v[3]) + o, data(&v[4]) + o,
                data(&v[5]) + o, vec ? vec + 3 * o : NULL, NULL);
    }
    release(v, 6);
    Py_RETURN_NONE;
}

/* rk4(y0, rho_o, thrust | None, h, substeps, y1, kin | None, slack | None, max_stretch) -> status
 *
 * `substeps` RK4 steps of every scenario, thrust and rho_o held; y1 may be y0. kin (4, B, T)
 * receives length, rate and tension of the final state and a copy of rho_o; slack (B, T)
 * whether each tether is shorter than rho_o. Status: 0 healthy, 1 a state is not finite,
 * 2 a tether is longer than max_stretch * max(rho_o, 1e-9) (health.py says which and why).
 */
static PyObject *kernel_rk4(FormationKernel *K, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 9, "rk4") < 0) return NULL;
    Py_ssize_t m = 6 * K->n, bt = K->batch * K->t;
    double h = PyFloat_AsDouble(args[3]);
    long substeps = PyLong_AsLong(args[4]);
    double max_stretch = PyFloat_AsDouble(args[8]);
    if (PyErr_Occurred()) return NULL;
    Py_buffer v[6];
    memset(v, 0, sizeof v);
    if (get_array(args[0], &v[0], "d", K->batch * m, 0, 0, "y0") < 0 ||
        get_array(args[1], &v[1], "d", bt, 0, 0, "rho_o") < 0 ||
        get_array(args[2], &v[2], "d", K->batch * 3 * K->n, 0, 1, "thrust") < 0 ||
        get_array(args[5], &v[3], "d", K->batch * m, 1, 0, "y1") < 0 ||
        get_array(args[6], &v[4], "d", 4 * bt, 1, 1, "kin") < 0 ||
        get_array(args[7], &v[5], "?", bt, 1, 1, "slack") < 0) {
        release(v, 6);
        return NULL;
    }
    const double *y0 = data(&v[0]), *rho = data(&v[1]), *th = data(&v[2]);
    double *y1 = data(&v[3]), *kin = data(&v[4]);
    unsigned char *slack = v[5].obj ? (unsigned char *)v[5].buf : NULL;
    double *scratch = K->work + 4 * m + 3 * K->n;   /* length, rate, tension if kin is not wanted */
    int status = HEALTHY;
    for (Py_ssize_t b = 0; b < K->batch; b++) {
        Py_ssize_t o = b * K->t;
        double *yb = y1 + b * m;
        rk4(K, b, y0 + b * m, rho + o, th ? th + b * 3 * K->n : NULL, h, substeps, yb);
        for (Py_ssize_t q = 0; q < m; q++)
            if (!isfinite(yb[q])) { status = NON_FINITE; break; }
        if (!K->t) continue;
        double *len = kin ? kin + o : scratch, *rt = kin ? kin + bt + o : scratch + K->t,
               *tn = kin ? kin + 2 * bt + o : scratch + 2 * K->t;
        tethers(K, b, yb, rho + o, len, rt, tn, NULL, NULL);
        if (kin) memcpy(kin + 3 * bt + o, rho + o, sizeof(double) * K->t);
        for (Py_ssize_t t = 0; t < K->t; t++) {
            if (slack) slack[o + t] = len[t] < rho[o + t];
            double floor = rho[o + t] > 1e-9 ? rho[o + t] : 1e-9;
            if (status == HEALTHY && len[t] > max_stretch * floor) status = OVERSTRETCHED;
        }
    }
    release(v, 6);
    return PyLong_FromLong(status);
}

/* rk4_half_spring(y (1, 2, N, 3), rho_o (1, T), h, substeps, deadband, thrust, mean (N, 3), dt,
 *                 counts (2,)): `substeps` RK4 steps of the scenario in place, the half-spring
 * law asked at every stage (rk4_half_spring above); mean and counts are added to. One scenario. */
static PyObject *kernel_rk4_half_spring(FormationKernel *K, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 9, "rk4_half_spring") < 0) return NULL;
    if (K->batch != 1) {
        PyErr_SetString(PyExc_ValueError, "rk4_half_spring: one scenario only (batch 1)");
        return NULL;
    }
    double h = PyFloat_AsDouble(args[2]);
    long substeps = PyLong_AsLong(args[3]);
    double deadband = PyFloat_AsDouble(args[4]), thrust = PyFloat_AsDouble(args[5]);
    double dt = PyFloat_AsDouble(args[7]);
    if (PyErr_Occurred()) return NULL;
    if (substeps < 1) {
        PyErr_SetString(PyExc_ValueError, "rk4_half_spring: substeps must be at least 1");
        return NULL;
    }
    Py_buffer v[4];
    memset(v, 0, sizeof v);
    if (get_array(args[0], &v[0], "d", 6 * K->n, 1, 0, "y") < 0 ||
        get_array(args[1], &v[1], "d", K->t, 0, 0, "rho_o") < 0 ||
        get_array(args[6], &v[2], "d", 3 * K->n, 1, 0, "mean") < 0 ||
        get_array(args[8], &v[3], "d", 2, 1, 0, "counts") < 0) {
        release(v, 4);
        return NULL;
    }
    rk4_half_spring(K, data(&v[0]), data(&v[1]), h, substeps, deadband, thrust, data(&v[2]), dt, data(&v[3]));
    release(v, 4);
    Py_RETURN_NONE;
}

static PyMethodDef kernel_methods[] = {
    {"derivative", (PyCFunction)(void (*)(void))kernel_derivative, METH_FASTCALL,
     "derivative(y, rho_o, thrust | None, out): dy/dt of the batch (B, 2, N, 3) into out."},
    {"tethers", (PyCFunction)(void (*)(void))kernel_tethers, METH_FASTCALL,
     "tethers(y, rho_o, vector | None, length, rate, tension): eqs 5.50-5.52, arrays (B, T)."},
    {"rk4", (PyCFunction)(void (*)(void))kernel_rk4, METH_FASTCALL,
     "rk4(y0, rho_o, thrust | None, h, substeps, y1, kin | None, slack | None, max_stretch) -> "
     "status: `substeps` RK4 steps, commands held; 0 healthy, 1 non-finite, 2 overstretched."},
    {"rk4_half_spring", (PyCFunction)(void (*)(void))kernel_rk4_half_spring, METH_FASTCALL,
     "rk4_half_spring(y, rho_o, h, substeps, deadband, thrust, mean, dt, counts): RK4 steps in place "
     "with the half-spring law (eq 6.3) at every stage; mean thrust and firing counts added to."},
    {NULL, NULL, 0, NULL}};

static PyTypeObject FormationKernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "tether_sim.core._kernel.FormationKernel",
    .tp_basicsize = sizeof(FormationKernel),
    .tp_dealloc = (destructor)kernel_free,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "FormationKernel(masses (B,N), pairs (T,2) int64, models bytes (T,), stiffness (B,T), "
              "damping (B,T), seed_damper, j2_form, mu, j2_coef): the fixed parameters of a batch.",
    .tp_methods = kernel_methods,
    .tp_new = kernel_new,
};

/* thrust_check(thrust (N, 3)) -> (all finite, largest |F| of the finite rows): the command guard's one look. */
static PyObject *thrust_check(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 1, "thrust_check") < 0) return NULL;
    Py_buffer v;
    if (PyObject_GetBuffer(args[0], &v, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) return NULL;
    if (v.itemsize != 8 || v.len % 24 || !v.format || strchr(v.format, 'd') == NULL) {
        PyBuffer_Release(&v);
        PyErr_SetString(PyExc_ValueError, "thrust_check: expected a (N, 3) float64 array");
        return NULL;
    }
    const double *a = v.buf;
    Py_ssize_t n = v.len / 24;
    int finite = 1;
    double largest = 0.0;
    for (Py_ssize_t i = 0; i < n; i++) {
        double x = a[3 * i], y = a[3 * i + 1], z = a[3 * i + 2];
        if (!isfinite(x) || !isfinite(y) || !isfinite(z)) { finite = 0; continue; }
        double mag = sqrt(x * x + y * y + z * z);
        if (mag > largest) largest = mag;
    }
    PyBuffer_Release(&v);
    return Py_BuildValue("(Nd)", PyBool_FromLong(finite), largest);
}

/* A C-contiguous float64 buffer of n items (n < 0: any multiple of 3), or -1 with a ValueError. */
static int get_doubles(PyObject *obj, Py_buffer *v, Py_ssize_t n, const char *what, int writable)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, v, flags) < 0) return -1;
    int ok = v->itemsize == 8 && v->format && strchr(v->format, 'd') != NULL
             && (n < 0 ? v->len % 24 == 0 : v->len == 8 * n);
    if (!ok) {
        PyBuffer_Release(v);
        if (n < 0)
            PyErr_Format(PyExc_ValueError, "%s: expected a C-contiguous float64 (N, 3) array", what);
        else
            PyErr_Format(PyExc_ValueError, "%s: expected %zd C-contiguous float64 items", what, n);
        return -1;
    }
    return 0;
}

/* A C-contiguous (T, 2) int64 buffer of body indices below n_bodies: T, or -1 with a ValueError
 * naming the function `fn` (the view is released then). */
static Py_ssize_t get_pairs(PyObject *obj, Py_buffer *v, Py_ssize_t n_bodies, const char *fn)
{
    if (PyObject_GetBuffer(obj, v, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        v->obj = NULL;
        return -1;
    }
    const char *why = NULL;
    if (v->itemsize != 8 || v->len % 16 || !v->format || strpbrk(v->format, "lq") == NULL)
        why = "expected a C-contiguous (T, 2) int64 array";
    const int64_t *pairs = v->buf;
    for (Py_ssize_t t = 0; !why && t < v->len / 8; t++)
        if (pairs[t] < 0 || pairs[t] >= n_bodies)
            why = "a body index out of range";
    if (why) {
        PyBuffer_Release(v);
        v->obj = NULL;
        PyErr_Format(PyExc_ValueError, "%s: pairs: %s", fn, why);
        return -1;
    }
    return v->len / 16;
}

/* half_spring(position (N, 3), pairs (T, 2) int64, length (T,), rho_o (T,), deadband, thrust,
   out (N, 3)) -> whether any pair fires: half_spring_thrust of these arrays (eq 6.3). */
static PyObject *half_spring(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 7, "half_spring") < 0) return NULL;
    double deadband = PyFloat_AsDouble(args[4]), thrust = PyFloat_AsDouble(args[5]);
    if (PyErr_Occurred()) return NULL;
    Py_buffer v[5];
    memset(v, 0, sizeof v);
    if (get_doubles(args[0], &v[0], -1, "position", 0) < 0) return NULL;
    Py_ssize_t n = v[0].len / 24, m = get_pairs(args[1], &v[1], n, "half_spring");
    if (m < 0 || get_doubles(args[2], &v[2], m, "length", 0) < 0 || get_doubles(args[3], &v[3], m, "rho_o", 0) < 0 ||
        get_doubles(args[6], &v[4], 3 * n, "out", 1) < 0) {
        release(v, 5);
        return NULL;
    }
    int fired = half_spring_thrust(data(&v[0]), v[1].buf, n, m, data(&v[2]), data(&v[3]), deadband, thrust,
                                   data(&v[4]), NULL, NULL) > 0;
    release(v, 5);
    return PyBool_FromLong(fired);
}

/* numpy's maximum and minimum of float64 (a NaN in the first wins; equal: the second). */
static double numpy_maximum(double a, double b) { return isnan(a) ? a : (a > b ? a : b); }
static double numpy_minimum(double a, double b) { return isnan(a) ? a : (a < b ? a : b); }

/* half_spring_pwm(position (N, 3), pairs (T, 2) int64, masses (N,), length (T,), rate (T,),
   rho_o (T,), dt, thrust, deadband, recovery, out (N, 3)) -> whether any pair fires. The
   sampled-data half-spring (tether_control/laws/half_spring_pwm.py, section 6.1, eqs 5.51-5.52):
   a pair whose free drift rho + rho_dot dt ends below rho_o - Q_d, and that is not already
   separating at (rho_o - Q_d - rho) / T_r, gets the mean force min(mu (v* - rho_dot) / dt, F_t)
   along r_ij. The law's numpy operations in their order (np.add.at adds every pair's -u to its
   i first, then every +u to its j), so both give the same bits. */
static PyObject *half_spring_pwm(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 11, "half_spring_pwm") < 0) return NULL;
    double dt = PyFloat_AsDouble(args[6]), thrust = PyFloat_AsDouble(args[7]);
    double deadband = PyFloat_AsDouble(args[8]), recovery = PyFloat_AsDouble(args[9]);
    if (PyErr_Occurred()) return NULL;
    Py_buffer v[7];
    memset(v, 0, sizeof v);
    if (get_doubles(args[0], &v[0], -1, "position", 0) < 0) return NULL;
    Py_ssize_t n = v[0].len / 24;
    Py_ssize_t m = get_pairs(args[1], &v[1], n, "half_spring_pwm");
    if (m < 0) {
        release(v, 7);
        return NULL;
    }
    const int64_t *pairs = v[1].buf;
    if (get_doubles(args[2], &v[2], n, "masses", 0) < 0 || get_doubles(args[3], &v[3], m, "length", 0) < 0 ||
        get_doubles(args[4], &v[4], m, "rate", 0) < 0 || get_doubles(args[5], &v[5], m, "rho_o", 0) < 0 ||
        get_doubles(args[10], &v[6], 3 * n, "out", 1) < 0) {
        release(v, 7);
        return NULL;
    }
    const double *p = data(&v[0]), *mass = data(&v[2]), *rho = data(&v[3]), *rate = data(&v[4]),
                 *rho_o = data(&v[5]);
    double *out = data(&v[6]);
    memset(out, 0, sizeof(double) * 3 * n);
    int fired = 0;
    for (int side = 0; side < 2; side++)   /* every pair's i, then every pair's j (np.add.at) */
        for (Py_ssize_t t = 0; t < m; t++) {
            double floor = rho_o[t] - deadband;
            double target = numpy_maximum(floor - rho[t], 0.0) / recovery;
            if (!((rho[t] + rate[t] * dt < floor) && (rate[t] < target))) continue;
            int64_t i = pairs[2 * t], j = pairs[2 * t + 1];
            double mu = mass[i] * mass[j] / (mass[i] + mass[j]);
            double force = numpy_minimum(mu * (target - rate[t]) / dt, thrust);
            if (!(force > 0.0)) continue;
            fired = 1;
            const double *a = p + 3 * i, *b = p + 3 * j;
            double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double scale = force / sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            double *o = out + 3 * (side == 0 ? i : j);
            for (int k = 0; k < 3; k++) {
                double uk = u[k] * scale;
                o[k] += side == 0 ? -uk : uk;
            }
        }
    release(v, 7);
    return PyBool_FromLong(fired);
}

/* ---- the reference relative orbit (relative_orbit.py) ---------------------------------- */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *out)
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* numpy's float remainder (np.mod): the sign of the divisor. */
static double numpy_mod(double a, double b)
{
    double mod = fmod(a, b);
    if (mod != 0.0) {
        if ((b < 0.0) != (mod < 0.0)) mod += b;
    } else {
        mod = copysign(0.0, b);
    }
    return mod;
}

/* relative_orbit.kepler for one body and one time: Lagrange's f and g in the eccentric-anomaly
 * difference (Battin, chapter 4), the same formulas and Newton iterations as the numpy code. */
static int kepler_body(const double *r0, const double *v0, double dt, double mu, int iterations,
                       double *r_out, double *v_out)
{
    double r0n = sqrt(dot3(r0, r0));
    double alpha = 2.0 / r0n - dot3(v0, v0) / mu;                  /* 1 / a */
    if (!(alpha > 0.0)) return -1;
    double a = 1.0 / alpha, sigma0 = dot3(r0, v0) / sqrt(mu), n = sqrt(mu * pow(alpha, 3.0));
    double m = numpy_mod(n * dt, 2.0 * M_PI);
    double ec = 1.0 - r0n * alpha, es = sigma0 * sqrt(alpha);      /* e cos E0, e sin E0 */
    double e = m;
    for (int it = 0; it < iterations; it++) {
        double s = sin(e), c = cos(e);
        e -= (e - ec * s + es * (1.0 - c) - m) / (1.0 - ec * c + es * s);
    }
    double s = sin(e), c = cos(e);
    double r = a + (r0n - a) * c + sigma0 * sqrt(a) * s;
    double f = 1.0 - a / r0n * (1.0 - c), g = (m - e + s) / n;     /* whole turns removed from dt */
    double fdot = -sqrt(mu * a) / (r * r0n) * s, gdot = 1.0 - a / r * (1.0 - c);
    for (int k = 0; k < 3; k++) {
        r_out[k] = f * r0[k] + g * v0[k];
        v_out[k] = fdot * r0[k] + gdot * v0[k];
    }
    return 0;
}

/* kepler(r0 (N, 3), v0 (N, 3), dt, mu, iterations, r (N, 3), v (N, 3)): every body's two-body
 * state dt seconds on (relative_orbit.kepler of one time). ValueError for an unbound orbit. */
static PyObject *kepler(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 7, "kepler") < 0) return NULL;
    double dt = PyFloat_AsDouble(args[2]), mu = PyFloat_AsDouble(args[3]);
    long iterations = PyLong_AsLong(args[4]);
    if (PyErr_Occurred()) return NULL;
    Py_buffer v[4];
    memset(v, 0, sizeof v);
    if (get_doubles(args[0], &v[0], -1, "r0", 0) < 0) return NULL;
    Py_ssize_t n = v[0].len / 24;
    if (get_doubles(args[1], &v[1], 3 * n, "v0", 0) < 0 || get_doubles(args[5], &v[2], 3 * n, "r", 1) < 0 ||
        get_doubles(args[6], &v[3], 3 * n, "v", 1) < 0) {
        release(v, 4);
        return NULL;
    }
    int bad = 0;
    for (Py_ssize_t i = 0; i < n && !bad; i++)
        bad = kepler_body(data(&v[0]) + 3 * i, data(&v[1]) + 3 * i, dt, mu, (int)iterations,
                          data(&v[2]) + 3 * i, data(&v[3]) + 3 * i);
    release(v, 4);
    if (bad) {
        PyErr_SetString(PyExc_ValueError, "a body is not on a bound orbit: no reference relative orbit");
        return NULL;
    }
    Py_RETURN_NONE;
}

/* hill_state(position (N, 3), velocity (N, 3), masses (N,), dr (N, 3), dv (N, 3), c (3, 3)):
 * each body relative to the CoM in the CoM's orbit frame, its velocity as seen in that
 * rotating frame, and the frame C^ei (relative_orbit.hill_state, eqs 5.63-5.67). */
static PyObject *hill_state(PyObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_args(nargs, 6, "hill_state") < 0) return NULL;
    Py_buffer v[6];
    memset(v, 0, sizeof v);
    if (get_doubles(args[0], &v[0], -1, "position", 0) < 0) return NULL;
    Py_ssize_t n = v[0].len / 24;
    if (get_doubles(args[1], &v[1], 3 * n, "velocity", 0) < 0 || get_doubles(args[2], &v[2], n, "masses", 0) < 0 ||
        get_doubles(args[3], &v[3], 3 * n, "dr", 1) < 0 || get_doubles(args[4], &v[4], 3 * n, "dv", 1) < 0 ||
        get_doubles(args[5], &v[5], 9, "c", 1) < 0) {
        release(v, 6);
        return NULL;
    }
    const double *pos = data(&v[0]), *vel = data(&v[1]), *mass = data(&v[2]);
    double *dr = data(&v[3]), *dv = data(&v[4]), *c = data(&v[5]);
    double total = numpy_sum(mass, n), rc[3] = {0.0, 0.0, 0.0}, vc[3] = {0.0, 0.0, 0.0};
    for (Py_ssize_t i = 0; i < n; i++) {
        double w = mass[i] / total;
        for (int k = 0; k < 3; k++) {
            rc[k] += w * pos[3 * i + k];
            vc[k] += w * vel[3 * i + k];
        }
    }
    double h[3], *e1 = c, *e2 = c + 3, *e3 = c + 6;                 /* frames.orbit_frame */
    double rn = sqrt(dot3(rc, rc));
    cross3(rc, vc, h);
    double hn = sqrt(dot3(h, h)), r2 = dot3(rc, rc), omega[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = rc[k] / rn;
        e3[k] = h[k] / hn;
        omega[k] = h[k] / r2;
    }
    cross3(e3, e1, e2);
    for (Py_ssize_t i = 0; i < n; i++) {
        double d[3], w[3], spin[3];
        for (int k = 0; k < 3; k++) d[k] = pos[3 * i + k] - rc[k];
        cross3(omega, d, spin);
        for (int k = 0; k < 3; k++) w[k] = vel[3 * i + k] - vc[k] - spin[k];
        for (int j = 0; j < 3; j++) {
            dr[3 * i + j] = dot3(c + 3 * j, d);
            dv[3 * i + j] = dot3(c + 3 * j, w);
        }
    }
    release(v, 6);
    Py_RETURN_NONE;
}

static PyMethodDef module_methods[] = {
    {"thrust_check", (PyCFunction)(void (*)(void))thrust_check, METH_FASTCALL,
     "thrust_check(thrust (N, 3)) -> (all finite, largest magnitude of the finite rows)."},
    {"half_spring", (PyCFunction)(void (*)(void))half_spring, METH_FASTCALL,
     "half_spring(position, pairs, length, rho_o, deadband, thrust, out) -> any pair fires (eq 6.3)."},
    {"half_spring_pwm", (PyCFunction)(void (*)(void))half_spring_pwm, METH_FASTCALL,
     "half_spring_pwm(position, pairs, masses, length, rate, rho_o, dt, thrust, deadband, recovery, out) "
     "-> any pair fires: the sampled-data half-spring."},
    {"kepler", (PyCFunction)(void (*)(void))kepler, METH_FASTCALL,
     "kepler(r0, v0, dt, mu, iterations, r, v): two-body states (N, 3) dt seconds on."},
    {"hill_state", (PyCFunction)(void (*)(void))hill_state, METH_FASTCALL,
     "hill_state(position, velocity, masses, dr, dv, c): CoM-relative states in the CoM's orbit frame."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef kernel_module = {
    PyModuleDef_HEAD_INIT, "_kernel", "Compiled step kernels of the formation dynamics.", -1,
    module_methods};

PyMODINIT_FUNC PyInit__kernel(void)
{
    if (PyType_Ready(&FormationKernelType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&kernel_module);
    if (!m)
        return NULL;
    Py_INCREF(&FormationKernelType);
    if (PyModule_AddObject(m, "FormationKernel", (PyObject *)&FormationKernelType) < 0) {
        Py_DECREF(&FormationKernelType);
        Py_DECREF(m);
        return NULL;
    }
    PyModule_AddIntConstant(m, "MODEL_NONE", MODEL_NONE);
    PyModule_AddIntConstant(m, "MODEL_TENSION_ONLY", MODEL_TENSION_ONLY);
    PyModule_AddIntConstant(m, "MODEL_FULL_SPRING", MODEL_FULL_SPRING);
    PyModule_AddIntConstant(m, "MODEL_QUADRATIC", MODEL_QUADRATIC);
    PyModule_AddIntConstant(m, "J2_NONE", J2_NONE);
    PyModule_AddIntConstant(m, "J2_TEXTBOOK", J2_TEXTBOOK);
    PyModule_AddIntConstant(m, "J2_SEED_EQ_6_5", J2_SEED_EQ_6_5);
    return m;
}
