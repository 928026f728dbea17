/*
 * Runtime of the compiled bicycle model.  Appended to the generated expressions
 * (expr_holonomic, expr_constraints, expr_dynamics, expr_energy, expr_geometry, each also
 * as expr_<set>_t(tq, ...), which reads the sines and cosines of the coordinates from tq)
 * by bicycle_sim.dynamics.codegen; NumpyBackend in bicycle_sim/dynamics/backend.py is the
 * same algorithm in Python.
 *
 * Integrated state y[10] = q1, q2, q3, q4, q6, q7, q8, u4, u6, u7 (the independent states).
 * Pitch q5 is solved from the holonomic constraint by Newton's method at every evaluation
 * (warm-started from *q5), and u1, u2, u3, u5, u8 from the five velocity constraints, so the
 * constraints hold to rounding error at every stage of every step.  The accelerations are
 * Kane's equations of the unconstrained system projected onto the constraint null space:
 *     u = C ui,  u' = C ui' + c,  (C^T M C) ui' = C^T (F - M c).
 *
 * Return codes: 0 success, 1 pitch did not converge, 2 singular constraint Jacobian,
 * 3 singular reduced mass matrix, 4 non-finite state, 5 accuracy lost near the steer
 * singularity (see accuracy_lost).
 */
#include <string.h>

/* codegen compiles the library as two units at once: BS_UNIT 1 defines the exported functions
 * of runtime.c, adaptive.c and sensors.c (BS_API), BS_UNIT 2 those of batch.c (BS_BATCH_API);
 * in the other unit they are static and, unused there, not compiled.  Without BS_UNIT one
 * unit defines them all. */
#if defined(BS_UNIT) && BS_UNIT == 2
#define BS_API static __attribute__((unused))
#else
#define BS_API
#endif
#if defined(BS_UNIT) && BS_UNIT == 1
#define BS_BATCH_API static __attribute__((unused))
#else
#define BS_BATCH_API
#endif

#define NQ 8
#define NY 10
#define NI 3
#define ND 5

static const int IND[NI] = {3, 5, 6};       /* u4, u6, u7 */
static const int DEP[ND] = {0, 1, 2, 4, 7}; /* u1, u2, u3, u5, u8 */
static const int YQ[7] = {0, 1, 2, 3, 5, 6, 7}; /* q index of y[0..6] */

#define NEWTON_MAX_ITER 50
#define NEWTON_STEP_TOL 1e-10 /* quadratic convergence: the last step leaves ~1e-20 */
/* The steer singularity: the rolling constraints are singular when the front wheel's heading
 * is perpendicular to the rear frame's (|steer| = pi/2 upright), where the dependent speeds
 * grow like tan(steer) of the independent ones.  SINGULAR_GATE bounds max |ud / ui| (0.86
 * upright and straight, 3 at |steer| ~ 1.3 rad upright); beyond it a step whose embedded
 * third-order error estimate of the independent speeds exceeds ACCURACY_TOL (relative to
 * 1 + their magnitude) is refused (code 5).  Measured in README ("The steer singularity"). */
#define SINGULAR_GATE 3.0
#define ACCURACY_TOL 5e-7

/* The sines and cosines of the coordinates are computed once per state (hoisted out of the
 * generated functions, whose expr_<set>_t variants read them from tq[2 i], tq[2 i + 1] for
 * q[i]): those of yaw, roll and steer once, that of the pitch once per Newton iteration.
 * The hoisted ones must be all the hot functions read (checked when compiling). */
#define HOT_TRIG ((1 << 2) | (1 << 3) | (1 << 4) | (1 << 6)) /* q3, q4, q5, q7 */
typedef char hot_trig_covers_holonomic[(EXPR_HOLONOMIC_TRIG & ~HOT_TRIG) ? -1 : 1];
typedef char hot_trig_covers_constraints[(EXPR_CONSTRAINTS_TRIG & ~HOT_TRIG) ? -1 : 1];
typedef char hot_trig_covers_dynamics[(EXPR_DYNAMICS_TRIG & ~HOT_TRIG) ? -1 : 1];

static void set_trig(double *tq, const double *q, int i)
{
    const double angle = q[i]; /* read once: tq may alias q, which would keep the compiler */
    tq[2 * i] = sin(angle);    /* from computing sin and cos with one sincos call */
    tq[2 * i + 1] = cos(angle);
}

/* Newton's method on the pitch q[4]; tq holds the sines and cosines of q3, q4, q7 and
 * receives those of the solved pitch. */
static int solve_pitch_trig(const double *p, double *q, double *tq)
{
    double h[2];
    set_trig(tq, q, 4);
    for (int it = 0; it < NEWTON_MAX_ITER; ++it) {
        expr_holonomic_t(tq, p, q, h);
        if (!isfinite(h[0]) || !isfinite(h[1]) || h[1] == 0.0)
            return 1;
        double step = h[0] / h[1];
        q[4] -= step;
        if (fabs(step) < NEWTON_STEP_TOL) {
            /* sin and cos of the pitch after this last step, to first order in the step
             * (|step| < 1e-10: the terms left out are below step^2 / 2 < 1e-20). */
            double s = tq[8], c = tq[9];
            tq[8] = s - c * step;
            tq[9] = c + s * step;
            return isfinite(q[4]) ? 0 : 1;
        }
        set_trig(tq, q, 4);
    }
    return 1;
}

/* Trigonometric functions of yaw, roll and steer. */
static void set_hot_trig(double *tq, const double *q)
{
    set_trig(tq, q, 2);
    set_trig(tq, q, 3);
    set_trig(tq, q, 6);
}

BS_API int bs_solve_pitch(const double *p, double *q)
{
    double tq[2 * NQ];
    set_hot_trig(tq, q);
    return solve_pitch_trig(p, q, tq);
}

/* LU factorisation with partial pivoting of the n x n row-major matrix a (in place; its
 * diagonal receives the reciprocals of the pivots, so that the solves multiply instead of
 * dividing).  Always inlined (like lu_solve), so that the callers' constant sizes (5, 3)
 * unroll the loops. */
static inline __attribute__((always_inline)) int lu_factor(double *a, int n, int *piv)
{
    for (int k = 0; k < n; ++k) {
        int m = k;
        double big = fabs(a[k * n + k]);
        for (int i = k + 1; i < n; ++i)
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                m = i;
            }
        if (!(big > 0.0))
            return 1;
        piv[k] = m;
        if (m != k)
            for (int j = 0; j < n; ++j) {
                double t = a[k * n + j];
                a[k * n + j] = a[m * n + j];
                a[m * n + j] = t;
            }
        const double inv = a[k * n + k] = 1.0 / a[k * n + k];
        for (int i = k + 1; i < n; ++i) {
            double f = a[i * n + k] *= inv;
            for (int j = k + 1; j < n; ++j)
                a[i * n + j] -= f * a[k * n + j];
        }
    }
    return 0;
}

/* Solve a x = b for the m right-hand sides in the columns of the n x m row-major x (b in,
 * x out), a and piv from lu_factor.  The columns are independent chains of operations: one
 * pass over all of them keeps the processor busy while each waits for its last result. */
static inline __attribute__((always_inline)) void lu_solve_m(const double *a, int n,
                                                              const int *piv, double *x,
                                                              int m)
{
    /* The row swaps were applied to whole rows of a: permute x first, then substitute. */
    for (int k = 0; k < n; ++k)
        for (int c = 0; c < m; ++c) {
            double t = x[piv[k] * m + c];
            x[piv[k] * m + c] = x[k * m + c];
            x[k * m + c] = t;
        }
    for (int k = 0; k < n; ++k)
        for (int i = k + 1; i < n; ++i)
            for (int c = 0; c < m; ++c)
                x[i * m + c] -= a[i * n + k] * x[k * m + c];
    for (int k = n - 1; k >= 0; --k)
        for (int c = 0; c < m; ++c) {
            double s = x[k * m + c];
            for (int j = k + 1; j < n; ++j)
                s -= a[k * n + j] * x[j * m + c];
            x[k * m + c] = s * a[k * n + k];
        }
}

static inline __attribute__((always_inline)) void lu_solve(const double *a, int n,
                                                            const int *piv, double *x)
{
    lu_solve_m(a, n, piv, x, 1);
}

typedef struct {
    double Ad[ND * ND]; /* LU of the dependent columns of A */
    int piv[ND];
    double Bm[ND * NI]; /* ud = Bm ui */
    double tq[2 * NQ];  /* sines and cosines of q3, q4, q5, q7 (see HOT_TRIG) */
} constraint_solution;

/* Fill q from y (solving q5) and u (solving the dependent speeds). */
static int full_state(const double *p, const double *y, double *q, double *u,
                      constraint_solution *cs)
{
    for (int i = 0; i < 7; ++i)
        q[YQ[i]] = y[i];
    set_hot_trig(cs->tq, q);
    int err = solve_pitch_trig(p, q, cs->tq);
    if (err)
        return err;
    double A[ND * NQ];
    expr_constraints_t(cs->tq, p, q, A);
    for (int i = 0; i < ND; ++i)
        for (int j = 0; j < ND; ++j)
            cs->Ad[i * ND + j] = A[i * NQ + DEP[j]];
    if (lu_factor(cs->Ad, ND, cs->piv))
        return 2;
    for (int i = 0; i < ND; ++i) /* Ad Bm = -A[:, IND] */
        for (int k = 0; k < NI; ++k)
            cs->Bm[i * NI + k] = -A[i * NQ + IND[k]];
    lu_solve_m(cs->Ad, ND, cs->piv, cs->Bm, NI);
    for (int k = 0; k < NI; ++k)
        u[IND[k]] = y[7 + k];
    for (int i = 0; i < ND; ++i) {
        double s = 0.0;
        for (int k = 0; k < NI; ++k)
            s += cs->Bm[i * NI + k] * y[7 + k];
        u[DEP[i]] = s;
    }
    return 0;
}

/* Accelerations u'[8] at the consistent state (q, u) with torques T; cs is full_state's at
 * this q (its tq included).  With the speeds in the
 * order ORDER (independent, then dependent) Cm = [I; Bm] and c = [0; cd], so the products
 * skip the identity and the zeros: r = F - M[:, dep] cd, MC = M[:, ind] + M[:, dep] Bm,
 * Mr = MC[ind] + Bm^T MC[dep], Mr x = r[ind] + Bm^T r[dep]. */
static int accelerations(const double *p, const double *q, const double *u, const double *T,
                         const constraint_solution *cs, double *ud)
{
    static const int ORDER[NQ] = {3, 5, 6, 0, 1, 2, 4, 7}; /* IND, then DEP */
    double M[NQ * NQ], F[NQ], b[ND];
    expr_dynamics_t(cs->tq, p, q, u, T, M, F, b);
    double Mp[NQ][NQ]; /* M reordered; only its upper triangle is generated */
    for (int i = 0; i < NQ; ++i)
        for (int j = 0; j < NQ; ++j) {
            int a = ORDER[i], c = ORDER[j];
            Mp[i][j] = a <= c ? M[a * NQ + c] : M[c * NQ + a];
        }
    double cd[ND]; /* c: dependent rows -Ad^-1 b, independent rows 0 */
    for (int i = 0; i < ND; ++i)
        cd[i] = -b[i];
    lu_solve(cs->Ad, ND, cs->piv, cd);
    double r[NQ], MC[NQ][NI];
    for (int i = 0; i < NQ; ++i) {
        double s = F[ORDER[i]];
        for (int d = 0; d < ND; ++d)
            s -= Mp[i][NI + d] * cd[d];
        r[i] = s;
        for (int k = 0; k < NI; ++k) {
            double t = Mp[i][k];
            for (int d = 0; d < ND; ++d)
                t += Mp[i][NI + d] * cs->Bm[d * NI + k];
            MC[i][k] = t;
        }
    }
    double Mr[NI * NI], x[NI];
    int piv[NI];
    for (int k = 0; k < NI; ++k) {
        double s = r[k];
        for (int d = 0; d < ND; ++d)
            s += cs->Bm[d * NI + k] * r[NI + d];
        x[k] = s;
        for (int l = 0; l < NI; ++l) {
            double t = MC[k][l];
            for (int d = 0; d < ND; ++d)
                t += cs->Bm[d * NI + k] * MC[NI + d][l];
            Mr[k * NI + l] = t;
        }
    }
    if (lu_factor(Mr, NI, piv))
        return 3;
    lu_solve(Mr, NI, piv, x);
    for (int k = 0; k < NI; ++k)
        ud[IND[k]] = x[k];
    for (int d = 0; d < ND; ++d) {
        double s = cd[d];
        for (int k = 0; k < NI; ++k)
            s += cs->Bm[d * NI + k] * x[k];
        ud[DEP[d]] = s;
    }
    return 0;
}

/* State derivative dy[10] at y; q[8] in/out (q[4] is the pitch warm start); if amp is not
 * NULL it receives max |Bm| (how much the constraints amplify the independent speeds). */
static int derivative_amp(const double *p, const double *y, const double *T, double *q,
                          double *dy, double *amp)
{
    double u[NQ], ud[NQ];
    constraint_solution cs;
    int err = full_state(p, y, q, u, &cs);
    if (err)
        return err;
    if (amp != NULL) {
        *amp = 0.0;
        for (int i = 0; i < ND * NI; ++i)
            if (!(fabs(cs.Bm[i]) <= *amp))
                *amp = fabs(cs.Bm[i]);
    }
    err = accelerations(p, q, u, T, &cs, ud);
    if (err)
        return err;
    for (int i = 0; i < 7; ++i)
        dy[i] = u[YQ[i]];
    for (int k = 0; k < NI; ++k)
        dy[7 + k] = ud[IND[k]];
    return 0;
}

static int derivative(const double *p, const double *y, const double *T, double *q,
                      double *dy)
{
    return derivative_amp(p, y, T, q, dy, NULL);
}

/*
 * Near the steer singularity (amp > SINGULAR_GATE): is the step y -> yt inaccurate?  k5 is
 * the derivative at yt (the next step's k1); with it, b = (1/6, 1/3, 1/3, 0, 1/6) is an
 * embedded third-order solution, and dt/6 (k4 - k5) the difference from the RK4 one.
 */
static int accuracy_lost(const double *k4, const double *k5, const double *yt, double dt,
                         double amp)
{
    if (!(amp > SINGULAR_GATE))
        return 0;
    double e = 0.0, scale = 1.0;
    for (int i = 7; i < NY; ++i) {
        double d = fabs(k4[i] - k5[i]);
        if (!(d <= e))
            e = d;
        if (1.0 + fabs(yt[i]) > scale)
            scale = 1.0 + fabs(yt[i]);
    }
    return !(dt / 6.0 * e <= ACCURACY_TOL * scale);
}

/* Consistent q[8], u[8] (and, if ud is not NULL, u'[8]) at y; q[4] in: pitch warm start. */
BS_API int bs_evaluate(const double *p, const double *y, const double *T, double *q, double *u,
                       double *ud)
{
    constraint_solution cs;
    int err = full_state(p, y, q, u, &cs);
    if (err || ud == NULL)
        return err;
    return accelerations(p, q, u, T, &cs, ud);
}

/* Consistent q[8], u[8] at y, pitch warm-started from q5: the end of bs_step and of the
 * batch engine's calls.  One function of unit 1, never inlined, so that both use the same
 * machine code (inlined elsewhere, the compiler may fuse other products and sums). */
#if defined(BS_UNIT) && BS_UNIT == 2
int bs_consistent(const double *p, const double *y, double q5, double *q, double *u);
#else
__attribute__((noinline)) int bs_consistent(const double *p, const double *y, double q5,
                                            double *q, double *u)
{
    constraint_solution cs;
    memset(q, 0, NQ * sizeof *q);
    q[4] = q5;
    return full_state(p, y, q, u, &cs);
}
#endif

/*
 * n classic fourth-order Runge-Kutta steps of size dt with constant torques T; then q_out,
 * u_out receive the consistent coordinates and speeds.  On failure y and *q5 keep the last
 * good state and the number of steps done is in *done.  The derivative at each new state is
 * the next step's k1 and gives the accuracy check near the steer singularity (code 5: the
 * step is not taken).
 */
BS_API int bs_step(const double *p, double *y, double *q5, const double *T, double dt, long n,
                   long *done, double *q_out, double *u_out)
{
    double q[NQ] = {0};
    double k1[NY], k2[NY], k3[NY], k4[NY], k5[NY], yt[NY];
    *done = 0;
    for (long s = 0; s < n; ++s) {
        int err;
        if (s == 0) { /* later steps: k1 (and q) from the previous step's k5 */
            q[4] = *q5;
            if ((err = derivative(p, y, T, q, k1)))
                return err;
        }
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k1[i];
        if ((err = derivative(p, yt, T, q, k2)))
            return err;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k2[i];
        if ((err = derivative(p, yt, T, q, k3)))
            return err;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt * k3[i];
        if ((err = derivative(p, yt, T, q, k4)))
            return err;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        /* Pitch at the new state, warm-started from the last stage (at y + dt k3). */
        for (int i = 0; i < 7; ++i)
            q[YQ[i]] = yt[i];
        if ((err = bs_solve_pitch(p, q)))
            return err;
        for (int i = 0; i < NY; ++i)
            if (!isfinite(yt[i]))
                return 4;
        double q5_new = q[4], amp;
        err = derivative_amp(p, yt, T, q, k5, &amp);
        if (!err && accuracy_lost(k4, k5, yt, dt, amp))
            return 5;
        memcpy(y, yt, sizeof yt);
        *q5 = q5_new;
        *done = s + 1;
        if (err) /* as if it were the next step's k1 */
            return err;
        memcpy(k1, k5, sizeof k5);
    }
    return bs_consistent(p, y, *q5, q_out, u_out);
}

BS_API double bs_energy(const double *p, const double *q, const double *u)
{
    double e;
    expr_energy(p, q, u, &e);
    return e;
}

BS_API void bs_constraints(const double *p, const double *q, const double *u, double *res)
{
    /* res[0]: holonomic [m]; res[1..5]: A u [m/s]. */
    double h[2], A[ND * NQ];
    expr_holonomic(p, q, h);
    res[0] = h[0];
    expr_constraints(p, q, A);
    for (int i = 0; i < ND; ++i) {
        double s = 0.0;
        for (int j = 0; j < NQ; ++j)
            s += A[i * NQ + j] * u[j];
        res[1 + i] = s;
    }
}

BS_API void bs_geometry(const double *p, const double *q, double *P, double *R)
{
    expr_geometry(p, q, P, R);
}

/*
 * For benchmarks/bench_core.py: evaluate n times either the generated expressions one
 * state derivative needs (what = 0: dynamics, constraints and one holonomic evaluation) or
 * the whole derivative (what = 1: plus pitch by Newton, dependent speeds and projection).
 */
/* Outputs of bs_repeat live at file scope so that the compiler cannot drop the work. */
static double bench_out[NQ * NQ + NQ + ND + ND * NQ + 2 + NY];

BS_API int bs_repeat(int what, const double *p, const double *y, const double *T, long n)
{
    double q[NQ] = {0}, u[NQ] = {0}, yv[NY];
    double *M = bench_out, *F = M + NQ * NQ, *b = F + NQ, *A = b + ND, *h = A + ND * NQ;
    double *dy = h + 2;
    int err = 0;
    memcpy(yv, y, sizeof yv);
    for (int i = 0; i < 7; ++i)
        q[YQ[i]] = y[i];
    for (int k = 0; k < NQ; ++k)
        u[k] = 0.1 * (k + 1);
    q[4] = 0.3;
    bs_solve_pitch(p, q);
    for (long s = 0; s < n && !err; ++s) {
        /* A different state every time (the roll changes by 1e-12 rad a call). */
        q[3] += 1e-12;
        yv[3] += 1e-12;
        if (what == 0) {
            expr_holonomic(p, q, h);
            expr_constraints(p, q, A);
            expr_dynamics(p, q, u, T, M, F, b);
        } else {
            err = derivative(p, yv, T, q, dy);
        }
    }
    return err;
}
