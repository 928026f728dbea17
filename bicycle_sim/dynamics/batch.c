/*
 * The batch engine: many bicycles with one parameter set, stepped in one C call
 * (bicycle_sim.dynamics.batch.BatchSimulator binds it with ctypes, which releases the GIL,
 * so Python threads can step disjoint slices of members at the same time).
 *
 * Concatenated after runtime.c.  The members are stepped BS_LANES at a time: each lane of a
 * vector (GCC vector extensions, vd) is one bicycle, and every operation of bs_step's
 * algorithm is done on all lanes at once, with the generated expressions' vector variants
 * (expr_<set>_v).  What differs between lanes is done lane by lane with the same scalar
 * operations: the sines and cosines, Newton's convergence test, the pivot choice (as a
 * selection), the error codes, the singularity check and the fall check.  A lane is a member
 * alone: no operation mixes lanes, so a member's result does not depend on which members
 * share its vector, and it equals a Simulator run (to the contraction of a*b + c into fused
 * multiply-adds, which the compiler decides for the scalar and vector code separately).
 * Member i's arrays: y + NY i, q5 + i, T + NT i, q + NQ i, u + NQ i; steps[i], error[i],
 * fallen[i].
 */

#define NT 3 /* torques T4, T6, T7 */
#define W BS_LANES
#define FELL (-1) /* a lane's stop code when its bicycle fell (its error stays 0) */

static inline vd vsel(vl m, vd a, vd b) /* a where m, else b */
{
    return (vd)(((vl)a & m) | ((vl)b & ~m));
}

static inline vd vabs(vd x)
{
    return (vd)((vl)x & 0x7fffffffffffffffLL);
}

static void set_trig_v(vd *tq, const vd *q, int i)
{
    for (int l = 0; l < W; ++l) {
        const double angle = q[i][l];
        tq[2 * i][l] = sin(angle);
        tq[2 * i + 1][l] = cos(angle);
    }
}

/* set_hot_trig on every lane: yaw, roll and steer. */
static void set_hot_trig_v(vd *tq, const vd *q)
{
    set_trig_v(tq, q, 2);
    set_trig_v(tq, q, 3);
    set_trig_v(tq, q, 6);
}

/* solve_pitch_trig on the lanes whose stop code e[l] is 0 (a failure sets it to 1). */
static void solve_pitch_v(const double *p, vd *q, vd *tq, int *e)
{
    int todo[W], left = 0;
    for (int l = 0; l < W; ++l)
        left += todo[l] = !e[l];
    set_trig_v(tq, q, 4);
    for (int it = 0; it < NEWTON_MAX_ITER && left; ++it) {
        vd h[2];
        expr_holonomic_v(tq, p, q, h);
        const vd step = h[0] / h[1];
        for (int l = 0; l < W; ++l) {
            if (!todo[l])
                continue;
            if (!isfinite(h[0][l]) || !isfinite(h[1][l]) || h[1][l] == 0.0) {
                e[l] = 1;
                todo[l] = 0;
                --left;
                continue;
            }
            const double st = step[l];
            const double pitch = q[4][l] - st;
            q[4][l] = pitch;
            if (fabs(st) < NEWTON_STEP_TOL) {
                const double s = tq[8][l], c = tq[9][l];
                tq[8][l] = s - c * st;
                tq[9][l] = c + s * st;
                if (!isfinite(pitch))
                    e[l] = 1;
                todo[l] = 0;
                --left;
            } else {
                tq[8][l] = sin(pitch);
                tq[9][l] = cos(pitch);
            }
        }
    }
    for (int l = 0; l < W; ++l)
        if (todo[l])
            e[l] = 1;
}

/* lu_factor on every lane, each with its own pivots (piv[k][l]); a lane whose matrix is
 * singular gets the stop code `code` (if it has none). */
static inline __attribute__((always_inline)) void lu_factor_v(vd *a, int n, vl *piv, int *e,
                                                               int code)
{
    for (int k = 0; k < n; ++k) {
        vl m = (vl){0} + k;
        vd big = vabs(a[k * n + k]);
        for (int i = k + 1; i < n; ++i) {
            const vd v = vabs(a[i * n + k]);
            const vl larger = v > big;
            big = vsel(larger, v, big);
            m = (larger & i) | (~larger & m);
        }
        for (int l = 0; l < W; ++l)
            if (!(big[l] > 0.0) && !e[l])
                e[l] = code;
        piv[k] = m;
        for (int i = k + 1; i < n; ++i) {
            const vl swap = m == i;
            for (int j = 0; j < n; ++j) {
                const vd t = a[k * n + j];
                a[k * n + j] = vsel(swap, a[i * n + j], t);
                a[i * n + j] = vsel(swap, t, a[i * n + j]);
            }
        }
        const vd inv = a[k * n + k] = 1.0 / a[k * n + k];
        for (int i = k + 1; i < n; ++i) {
            const vd f = a[i * n + k] *= inv;
            for (int j = k + 1; j < n; ++j)
                a[i * n + j] -= f * a[k * n + j];
        }
    }
}

/* lu_solve_m on every lane. */
static inline __attribute__((always_inline)) void lu_solve_m_v(const vd *a, int n,
                                                                const vl *piv, vd *x, int m)
{
    for (int k = 0; k < n; ++k)
        for (int i = k + 1; i < n; ++i) {
            const vl swap = piv[k] == i;
            for (int c = 0; c < m; ++c) {
                const vd t = x[k * m + c];
                x[k * m + c] = vsel(swap, x[i * m + c], t);
                x[i * m + c] = vsel(swap, t, x[i * m + c]);
            }
        }
    for (int k = 0; k < n; ++k)
        for (int i = k + 1; i < n; ++i)
            for (int c = 0; c < m; ++c)
                x[i * m + c] -= a[i * n + k] * x[k * m + c];
    for (int k = n - 1; k >= 0; --k)
        for (int c = 0; c < m; ++c) {
            vd s = x[k * m + c];
            for (int j = k + 1; j < n; ++j)
                s -= a[k * n + j] * x[j * m + c];
            x[k * m + c] = s * a[k * n + k];
        }
}

typedef struct {
    vd Ad[ND * ND];
    vl piv[ND];
    vd Bm[ND * NI];
    vd tq[2 * NQ];
} constraint_solution_v;

/* full_state on every lane whose stop code is 0 (2: singular Jacobian; 1: pitch). */
static void full_state_v(const double *p, const vd *y, vd *q, vd *u,
                         constraint_solution_v *cs, int *e)
{
    for (int i = 0; i < 7; ++i)
        q[YQ[i]] = y[i];
    set_hot_trig_v(cs->tq, q);
    solve_pitch_v(p, q, cs->tq, e);
    vd A[ND * NQ];
    expr_constraints_v(cs->tq, p, q, A);
    for (int i = 0; i < ND; ++i)
        for (int j = 0; j < ND; ++j)
            cs->Ad[i * ND + j] = A[i * NQ + DEP[j]];
    lu_factor_v(cs->Ad, ND, cs->piv, e, 2);
    for (int i = 0; i < ND; ++i)
        for (int k = 0; k < NI; ++k)
            cs->Bm[i * NI + k] = -A[i * NQ + IND[k]];
    lu_solve_m_v(cs->Ad, ND, cs->piv, cs->Bm, NI);
    for (int k = 0; k < NI; ++k)
        u[IND[k]] = y[7 + k];
    for (int i = 0; i < ND; ++i) {
        vd s = VB(0.0);
        for (int k = 0; k < NI; ++k)
            s += cs->Bm[i * NI + k] * y[7 + k];
        u[DEP[i]] = s;
    }
}

/* accelerations on every lane (3: singular reduced mass matrix). */
static void accelerations_v(const double *p, const vd *q, const vd *u, const vd *T,
                            const constraint_solution_v *cs, vd *ud, int *e)
{
    static const int ORDER[NQ] = {3, 5, 6, 0, 1, 2, 4, 7}; /* IND, then DEP */
    vd M[NQ * NQ], F[NQ], b[ND];
    expr_dynamics_v(cs->tq, p, q, u, T, M, F, b);
    vd Mp[NQ][NQ];
    for (int i = 0; i < NQ; ++i)
        for (int j = 0; j < NQ; ++j) {
            int a = ORDER[i], c = ORDER[j];
            Mp[i][j] = a <= c ? M[a * NQ + c] : M[c * NQ + a];
        }
    vd cd[ND];
    for (int i = 0; i < ND; ++i)
        cd[i] = -b[i];
    lu_solve_m_v(cs->Ad, ND, cs->piv, cd, 1);
    vd r[NQ], MC[NQ][NI];
    for (int i = 0; i < NQ; ++i) {
        vd s = F[ORDER[i]];
        for (int d = 0; d < ND; ++d)
            s -= Mp[i][NI + d] * cd[d];
        r[i] = s;
        for (int k = 0; k < NI; ++k) {
            vd t = Mp[i][k];
            for (int d = 0; d < ND; ++d)
                t += Mp[i][NI + d] * cs->Bm[d * NI + k];
            MC[i][k] = t;
        }
    }
    vd Mr[NI * NI], x[NI];
    vl piv[NI];
    for (int k = 0; k < NI; ++k) {
        vd s = r[k];
        for (int d = 0; d < ND; ++d)
            s += cs->Bm[d * NI + k] * r[NI + d];
        x[k] = s;
        for (int l = 0; l < NI; ++l) {
            vd t = MC[k][l];
            for (int d = 0; d < ND; ++d)
                t += cs->Bm[d * NI + k] * MC[NI + d][l];
            Mr[k * NI + l] = t;
        }
    }
    lu_factor_v(Mr, NI, piv, e, 3);
    lu_solve_m_v(Mr, NI, piv, x, 1);
    for (int k = 0; k < NI; ++k)
        ud[IND[k]] = x[k];
    for (int d = 0; d < ND; ++d) {
        vd s = cd[d];
        for (int k = 0; k < NI; ++k)
            s += cs->Bm[d * NI + k] * x[k];
        ud[DEP[d]] = s;
    }
}

/* derivative_amp on every lane whose stop code is 0; amp (if not NULL): max |Bm| a lane. */
static void derivative_v(const double *p, const vd *y, const vd *T, vd *q, vd *dy, double *amp,
                         int *e)
{
    vd u[NQ], ud[NQ];
    constraint_solution_v cs;
    full_state_v(p, y, q, u, &cs, e);
    if (amp != NULL)
        for (int l = 0; l < W; ++l) {
            amp[l] = 0.0;
            for (int i = 0; i < ND * NI; ++i)
                if (!(fabs(cs.Bm[i][l]) <= amp[l]))
                    amp[l] = fabs(cs.Bm[i][l]);
        }
    accelerations_v(p, q, u, T, &cs, ud, e);
    for (int i = 0; i < 7; ++i)
        dy[i] = u[YQ[i]];
    for (int k = 0; k < NI; ++k)
        dy[7 + k] = ud[IND[k]];
}

/*
 * n RK4 steps (bs_step's) of the members of one vector, lanes with a nonzero stop code e[l]
 * excepted; each lane stops at its first error (e[l] its code; the step that failed is not
 * taken, but a failure of the derivative at the new state comes after the step), or when it
 * falls (e[l] FELL, the fall rule of bicycle_sim.loop.simulation after every step: roll y[3]
 * = q4, steer y[5] = q7).  y, q5 and steps[l] follow the steps taken.
 */
static void step_lanes(const double *p, vd *y, vd *q5, const vd *T, double dt, long n,
                       double fall_angle, double steer_limit, long long *steps, int *e)
{
    vd q[NQ] = {0};
    vd k1[NY], k2[NY], k3[NY], k4[NY], k5[NY], yt[NY];
    q[4] = *q5;
    derivative_v(p, y, T, q, k1, NULL, e);
    for (long s = 0; s < n; ++s) {
        int running = 0;
        for (int l = 0; l < W; ++l)
            running |= !e[l];
        if (!running)
            break;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k1[i];
        derivative_v(p, yt, T, q, k2, NULL, e);
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k2[i];
        derivative_v(p, yt, T, q, k3, NULL, e);
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt * k3[i];
        derivative_v(p, yt, T, q, k4, NULL, e);
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        /* Pitch at the new state, warm-started from the last stage (bs_solve_pitch). */
        vd tq[2 * NQ];
        for (int i = 0; i < 7; ++i)
            q[YQ[i]] = yt[i];
        set_hot_trig_v(tq, q);
        solve_pitch_v(p, q, tq, e);
        for (int l = 0; l < W; ++l)
            for (int i = 0; i < NY && !e[l]; ++i)
                if (!isfinite(yt[i][l]))
                    e[l] = 4;
        const vd q5_new = q[4];
        int before[W];
        double amp[W];
        memcpy(before, e, sizeof before);
        derivative_v(p, yt, T, q, k5, amp, e);
        for (int l = 0; l < W; ++l) {
            if (before[l])
                continue;
            if (!e[l]) {
                double k4l[NY], k5l[NY], ytl[NY];
                for (int i = 0; i < NY; ++i) {
                    k4l[i] = k4[i][l];
                    k5l[i] = k5[i][l];
                    ytl[i] = yt[i][l];
                }
                if (accuracy_lost(k4l, k5l, ytl, dt, amp[l])) {
                    e[l] = 5;
                    continue;
                }
            }
            for (int i = 0; i < NY; ++i) /* the step is taken */
                y[i][l] = yt[i][l];
            (*q5)[l] = q5_new[l];
            ++steps[l];
            if (!e[l] && (fabs(y[3][l]) > fall_angle || fabs(y[5][l]) > steer_limit))
                e[l] = FELL;
        }
        memcpy(k1, k5, sizeof k5);
    }
}

/*
 * Advance every member of [first, last) that has neither fallen nor failed (error 0) by n
 * steps of dt with its constant torques, BS_LANES at a time; a member that falls or fails
 * stops there (error[i] its code).  q, u receive the consistent state at the last good one
 * (unchanged if it cannot be evaluated).  Return the number of members that stopped.
 */
BS_BATCH_API long bs_batch_step(const double *p, long first, long last, double *y,
                                double *q5, const double *T, double dt, long n,
                                double fall_angle, double steer_limit, long long *steps,
                                int *error, unsigned char *fallen, double *q, double *u)
{
    long stopped = 0, i = first;
    while (i < last) {
        long member[W];
        int lanes = 0;
        for (; i < last && lanes < W; ++i)
            if (!fallen[i] && !error[i])
                member[lanes++] = i;
        if (lanes == 0)
            break;
        vd yv[NY], q5v, Tv[NT];
        long long count[W];
        int e[W];
        for (int l = 0; l < W; ++l) { /* a lane left over repeats the first member, idle */
            const long m = member[l < lanes ? l : 0];
            for (int j = 0; j < NY; ++j)
                yv[j][l] = y[NY * m + j];
            for (int j = 0; j < NT; ++j)
                Tv[j][l] = T[NT * m + j];
            q5v[l] = q5[m];
            count[l] = steps[m];
            e[l] = l < lanes ? 0 : FELL;
        }
        step_lanes(p, yv, &q5v, Tv, dt, n, fall_angle, steer_limit, count, e);
        for (int l = 0; l < lanes; ++l) {
            const long m = member[l];
            for (int j = 0; j < NY; ++j)
                y[NY * m + j] = yv[j][l];
            q5[m] = q5v[l];
            steps[m] = count[l];
            fallen[m] = e[l] == FELL;
            error[m] = e[l] > 0 ? e[l] : 0;
            stopped += e[l] != 0;
            /* Consistent coordinates and speeds at the last good state. */
            double qc[NQ], uc[NQ];
            if (!bs_consistent(p, y + NY * m, q5[m], qc, uc)) {
                memcpy(q + NQ * m, qc, sizeof qc);
                memcpy(u + NQ * m, uc, sizeof uc);
            }
        }
    }
    return stopped;
}
