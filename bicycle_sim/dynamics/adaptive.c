/*
 * Adaptive integration of the compiled bicycle model: the explicit Runge-Kutta method of
 * Dormand and Prince of order 8 with embedded 5th- and 3rd-order error estimators (DOP853,
 * Hairer, Norsett and Wanner, "Solving Ordinary Differential Equations I", Sec. II.10) and its
 * 7th-order dense output.  Concatenated after runtime.c (bicycle_sim.dynamics.codegen
 * RUNTIME_SOURCES), whose derivative(), full_state() and bs_solve_pitch() it calls: every
 * stage solves the pitch from the holonomic constraint and the dependent speeds from the
 * velocity constraints, as bs_step does, so the constraints hold to rounding error at every
 * stage and at every output.
 *
 * The coefficients are Hairer's, copied as the doubles that scipy 1.17.1 has in
 * scipy/integrate/_ivp/dop853_coefficients.py (C, A, B = A[12], E3, E5, D).  The error norm,
 * the step-size control (safety 0.9, factor limits 0.2 and 10, exponent -1/8, no increase right
 * after a rejection), the initial step (Hairer's algorithm, scipy common.select_initial_step)
 * and the dense output follow scipy's DOP853 (scipy/integrate/_ivp/rk.py), so that
 * bicycle_sim.dynamics.adaptive can check this code against scipy's on the same derivative.
 * Unlike scipy, a trial step in which the model cannot be evaluated (a stage too far from the
 * last state for the pitch to converge, a singular constraint Jacobian, a non-finite state)
 * is rejected and retried with a step five times smaller; the error is returned only when the
 * step falls below the smallest step scipy allows (10 ulp of the time).
 *
 * The steer singularity: near |steer| = pi/2 the dependent speeds grow like tan(steer) of the
 * independent ones, and with them the derivatives of the independent speeds; the embedded
 * error estimates grow accordingly, so the control shrinks the steps and keeps the local
 * error within rtol, atol as the singularity nears, with no fixed gate like bs_step's accuracy
 * check.  What error control cannot see is a step that jumps across the singular
 * configurations (where the dependent columns of the constraint Jacobian are singular): its
 * stages straddle a pole and may agree by chance (measured: 2 m/s torque-free, one
 * trajectory call, the energy 93 times off after such a step).  So the sign of the
 * determinant of those columns is compared at both ends of every accepted step, and a step
 * that changes it is refused with bs_step's code 5 (accuracy lost near the singularity).
 *
 * Return codes: those of bs_step (1 pitch, 2 singular constraints, 3 singular reduced mass
 * matrix, 4 non-finite, 5 a step across the steer singularity), 6 step size too small, and
 * -1: max_steps steps taken, call again.
 */
#define DP_STAGES 12
#define DP_EXT 16
#define DP_SAFETY 0.9
#define DP_MIN_FACTOR 0.2
#define DP_MAX_FACTOR 10.0
#define DP_TOO_SMALL 6
#define DP_MORE (-1)

/* The nodes c of the tableau are not needed: the torques are constant, the system autonomous. */
static const double DP_A[DP_EXT][DP_EXT] = {
    [0] = {0},
    [1] = {[0] = 0.05260015195876773},
    [2] = {[0] = 0.0197250569845379, [1] = 0.0591751709536137},
    [3] = {[0] = 0.02958758547680685, [2] = 0.08876275643042054},
    [4] = {[0] = 0.2413651341592667, [2] = -0.8845494793282861, [3] = 0.924834003261792},
    [5] = {[0] = 0.037037037037037035, [3] = 0.17082860872947386, [4] = 0.12546768756682242},
    [6] = {[0] = 0.037109375, [3] = 0.17025221101954405, [4] = 0.06021653898045596,
            [5] = -0.017578125},
    [7] = {[0] = 0.03709200011850479, [3] = 0.17038392571223998, [4] = 0.10726203044637328,
            [5] = -0.015319437748624402, [6] = 0.008273789163814023},
    [8] = {[0] = 0.6241109587160757, [3] = -3.3608926294469414, [4] = -0.868219346841726,
            [5] = 27.59209969944671, [6] = 20.154067550477894, [7] = -43.48988418106996},
    [9] = {[0] = 0.47766253643826434, [3] = -2.4881146199716677, [4] = -0.590290826836843,
            [5] = 21.230051448181193, [6] = 15.279233632882423, [7] = -33.28821096898486,
            [8] = -0.020331201708508627},
    [10] = {[0] = -0.9371424300859873, [3] = 5.186372428844064, [4] = 1.0914373489967295,
            [5] = -8.149787010746927, [6] = -18.52006565999696, [7] = 22.739487099350505,
            [8] = 2.4936055526796523, [9] = -3.0467644718982196},
    [11] = {[0] = 2.273310147516538, [3] = -10.53449546673725, [4] = -2.0008720582248625,
            [5] = -17.9589318631188, [6] = 27.94888452941996, [7] = -2.8589982771350235,
            [8] = -8.87285693353063, [9] = 12.360567175794303, [10] = 0.6433927460157636},
    [12] = {[0] = 0.054293734116568765, [5] = 4.450312892752409, [6] = 1.8915178993145003,
            [7] = -5.801203960010585, [8] = 0.3111643669578199, [9] = -0.1521609496625161,
            [10] = 0.20136540080403034, [11] = 0.04471061572777259},
    [13] = {[0] = 0.056167502283047954, [6] = 0.25350021021662483, [7] = -0.2462390374708025,
            [8] = -0.12419142326381637, [9] = 0.15329179827876568, [10] = 0.00820105229563469,
            [11] = 0.007567897660545699, [12] = -0.008298},
    [14] = {[0] = 0.03183464816350214, [5] = 0.028300909672366776, [6] = 0.053541988307438566,
            [7] = -0.05492374857139099, [10] = -0.00010834732869724932,
            [11] = 0.0003825710908356584, [12] = -0.00034046500868740456,
            [13] = 0.1413124436746325},
    [15] = {[0] = -0.42889630158379194, [5] = -4.697621415361164, [6] = 7.683421196062599,
            [7] = 4.06898981839711, [8] = 0.3567271874552811, [12] = -0.0013990241651590145,
            [13] = 2.9475147891527724, [14] = -9.15095847217987},
};
static const double DP_E3[DP_STAGES + 1] = {
    [0] = -0.18980075407240762, [5] = 4.450312892752409, [6] = 1.8915178993145003,
    [7] = -5.801203960010585, [8] = -0.4226823213237919, [9] = -0.1521609496625161,
    [10] = 0.20136540080403034, [11] = 0.02265179219836082};
static const double DP_E5[DP_STAGES + 1] = {
    [0] = 0.01312004499419488, [5] = -1.2251564463762044, [6] = -0.4957589496572502,
    [7] = 1.6643771824549864, [8] = -0.35032884874997366, [9] = 0.3341791187130175,
    [10] = 0.08192320648511571, [11] = -0.022355307863886294};
static const double DP_D[4][DP_EXT] = {
    {[0] = -8.428938276109013, [5] = 0.5667149535193777, [6] = -3.0689499459498917,
     [7] = 2.38466765651207, [8] = 2.117034582445028, [9] = -0.871391583777973,
     [10] = 2.2404374302607883, [11] = 0.6315787787694688, [12] = -0.08899033645133331,
     [13] = 18.148505520854727, [14] = -9.194632392478356, [15] = -4.436036387594894},
    {[0] = 10.427508642579134, [5] = 242.28349177525817, [6] = 165.20045171727028,
     [7] = -374.5467547226902, [8] = -22.113666853125306, [9] = 7.733432668472264,
     [10] = -30.674084731089398, [11] = -9.332130526430229, [12] = 15.697238121770845,
     [13] = -31.139403219565178, [14] = -9.35292435884448, [15] = 35.81684148639408},
    {[0] = 19.985053242002433, [5] = -387.0373087493518, [6] = -189.17813819516758,
     [7] = 527.8081592054236, [8] = -11.57390253995963, [9] = 6.8812326946963,
     [10] = -1.0006050966910838, [11] = 0.7777137798053443, [12] = -2.778205752353508,
     [13] = -60.19669523126412, [14] = 84.32040550667716, [15] = 11.99229113618279},
    {[0] = -25.69393346270375, [5] = -154.18974869023643, [6] = -231.5293791760455,
     [7] = 357.6391179106141, [8] = 93.40532418362432, [9] = -37.45832313645163,
     [10] = 104.0996495089623, [11] = 29.8402934266605, [12] = -43.53345659001114,
     [13] = 96.32455395918828, [14] = -39.17726167561544, [15] = -149.72683625798564},
};

/* Which side of the steer singularity coordinates q are on: the sign of the determinant of
 * the dependent-speed columns of the constraint Jacobian (Gaussian elimination with partial
 * pivoting; 0 if singular). */
static int dp_side(const double *p, const double *q)
{
    double A[ND * NQ], a[ND][ND];
    expr_constraints(p, q, A);
    for (int i = 0; i < ND; ++i)
        for (int j = 0; j < ND; ++j)
            a[i][j] = A[i * NQ + DEP[j]];
    int sign = 1;
    for (int k = 0; k < ND; ++k) {
        int m = k;
        for (int i = k + 1; i < ND; ++i)
            if (fabs(a[i][k]) > fabs(a[m][k]))
                m = i;
        if (!(a[m][k] != 0.0))
            return 0;
        if (m != k) {
            sign = -sign;
            for (int j = 0; j < ND; ++j) {
                double t = a[k][j];
                a[k][j] = a[m][j];
                a[m][j] = t;
            }
        }
        if (a[k][k] < 0.0)
            sign = -sign;
        for (int i = k + 1; i < ND; ++i) {
            double f = a[i][k] / a[k][k];
            for (int j = k + 1; j < ND; ++j)
                a[i][j] -= f * a[k][j];
        }
    }
    return sign;
}

/* Root mean square of v[i] / scale[i]. */
static double dp_rms(const double *v, const double *scale)
{
    double s = 0.0;
    for (int i = 0; i < NY; ++i)
        s += (v[i] / scale[i]) * (v[i] / scale[i]);
    return sqrt(s / NY);
}

/* yt = y + h sum_j A[s][j] K[j], j < s. */
static void dp_stage_state(const double *y, double h, double K[][NY], int s, double *yt)
{
    for (int i = 0; i < NY; ++i) {
        double acc = 0.0;
        for (int j = 0; j < s; ++j)
            acc += DP_A[s][j] * K[j][i];
        yt[i] = y[i] + h * acc;
    }
}

/*
 * One trial step of size h from y with K[0] = f(y): stages K[1..11], the 8th-order y_new,
 * K[12] = f(y_new) and the error norm (scipy's DOP853 _estimate_error_norm).  q is the pitch
 * warm start in, and out the coordinates at y_new.  Returns an error code.
 */
static int dp_trial(const double *p, const double *T, const double *y, double h,
                    double K[][NY], double *y_new, double *q, double rtol, double atol,
                    double *norm, double *nev)
{
    double yt[NY];
    int err;
    for (int s = 1; s < DP_STAGES; ++s) {
        dp_stage_state(y, h, K, s, yt);
        *nev += 1;
        if ((err = derivative(p, yt, T, q, K[s])))
            return err;
    }
    dp_stage_state(y, h, K, DP_STAGES, y_new);
    for (int i = 0; i < NY; ++i)
        if (!isfinite(y_new[i]))
            return 4;
    *nev += 1;
    if ((err = derivative(p, y_new, T, q, K[DP_STAGES])))
        return err;
    double e5 = 0.0, e3 = 0.0;
    for (int i = 0; i < NY; ++i) {
        double scale = atol + fmax(fabs(y[i]), fabs(y_new[i])) * rtol;
        double a = 0.0, b = 0.0;
        for (int j = 0; j <= DP_STAGES; ++j) {
            a += DP_E5[j] * K[j][i];
            b += DP_E3[j] * K[j][i];
        }
        e5 += (a / scale) * (a / scale);
        e3 += (b / scale) * (b / scale);
    }
    *norm = (e5 == 0.0 && e3 == 0.0) ? 0.0 : fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * NY);
    return 0;
}

/* The extra stages K[13..15] and the interpolant F[7] of the accepted step y -> y_new. */
static int dp_dense(const double *p, const double *T, const double *y, const double *y_new,
                    double h, double K[][NY], double *q, double F[7][NY], double *nev)
{
    double yt[NY];
    int err;
    for (int s = DP_STAGES + 1; s < DP_EXT; ++s) {
        dp_stage_state(y, h, K, s, yt);
        *nev += 1;
        if ((err = derivative(p, yt, T, q, K[s])))
            return err;
    }
    for (int i = 0; i < NY; ++i) {
        double dy = y_new[i] - y[i];
        F[0][i] = dy;
        F[1][i] = h * K[0][i] - dy;
        F[2][i] = 2.0 * dy - h * (K[DP_STAGES][i] + K[0][i]);
        for (int r = 0; r < 4; ++r) {
            double acc = 0.0;
            for (int j = 0; j < DP_EXT; ++j)
                acc += DP_D[r][j] * K[j][i];
            F[3 + r][i] = h * acc;
        }
    }
    return 0;
}

/* y(x) = y_old + x (F0 + (1 - x) (F1 + x (F2 + ... (F5 + x F6)))), x in [0, 1]. */
static void dp_interpolate(double F[7][NY], const double *y_old, double x, double *yo)
{
    for (int i = 0; i < NY; ++i) {
        double v = 0.0;
        for (int r = 6; r >= 0; --r) {
            v += F[r][i];
            v *= (r % 2 == 0) ? x : 1.0 - x;
        }
        yo[i] = y_old[i] + v;
    }
}

/* Consistent q, u at the integrated state ys into output row k; the pitch warm start is that
 * of the previous output row (first: q5). */
static int dp_output(const double *p, const double *ys, double q5, double *q_out,
                     double *u_out, long k)
{
    constraint_solution cs;
    double *q = q_out + NQ * k;
    q[4] = k > 0 ? q[4 - NQ] : q5;
    return full_state(p, ys, q, u_out + NQ * k, &cs);
}

/* Hairer's initial step (scipy common.select_initial_step, error estimator order 7). */
static double dp_initial_step(const double *p, const double *T, const double *y,
                              const double *f0, double span, double *q, double rtol,
                              double atol, double *nev)
{
    double scale[NY], y1[NY], f1[NY], df[NY];
    for (int i = 0; i < NY; ++i)
        scale[i] = atol + fabs(y[i]) * rtol;
    double d0 = dp_rms(y, scale), d1 = dp_rms(f0, scale);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, span);
    for (int i = 0; i < NY; ++i)
        y1[i] = y[i] + h0 * f0[i];
    double q5 = q[4];
    *nev += 1;
    int err = derivative(p, y1, T, q, f1);
    q[4] = q5;
    if (err)
        return h0;
    for (int i = 0; i < NY; ++i)
        df[i] = f1[i] - f0[i];
    double d2 = dp_rms(df, scale) / h0;
    double h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? fmax(1e-6, h0 * 1e-3)
                                              : pow(0.01 / fmax(d1, d2), 1.0 / 8.0);
    return fmin(fmin(100.0 * h0, h1), span);
}

/* Write the outputs with times in (t, t_new] of the accepted step y -> y_new. */
static int dp_outputs(const double *p, const double *T, const double *y, const double *y_new,
                      double q5, double t, double t_new, double K[][NY], const double *t_out,
                      long n_out, double *q_out, double *u_out, double *st)
{
    double F[7][NY], ys[NY], q[NQ];
    int have_dense = 0, err;
    long k = (long)st[5];
    for (; k < n_out && t_out[k] <= t_new; ++k) {
        if (t_out[k] == t_new) {
            memcpy(ys, y_new, sizeof ys);
        } else {
            if (!have_dense) {
                q[4] = q5;
                if ((err = dp_dense(p, T, y, y_new, t_new - t, K, q, F, &st[4])))
                    return err;
                have_dense = 1;
            }
            dp_interpolate(F, y, (t_out[k] - t) / (t_new - t), ys);
        }
        if ((err = dp_output(p, ys, q5, q_out, u_out, k)))
            return err;
        st[5] = (double)(k + 1);
    }
    return 0;
}

/*
 * One accepted step from (t, y, K[0] = f(y)) of proposed size *h towards span, with
 * rejections and retries; y_new, K[12] = f(y_new) and *q5_new (its pitch) on success, and
 * *h the next proposal.  q[4] in: the pitch at y; *side: dp_side at y (code 5 if y_new is
 * on the other side).
 */
static int dp_accepted_step(const double *p, const double *T, const double *y, double t,
                            double span, double t_abs, double rtol, double atol,
                            double K[][NY], double *y_new, double *q5_new, double *h,
                            double *t_new, int *side, double *st)
{
    double q[NQ] = {0}, q5 = *q5_new, t_here = t_abs + t;
    double min_step = 10.0 * (nextafter(t_here, INFINITY) - t_here);
    int rejected = 0, err = 0;
    double h_abs = *h < min_step ? min_step : *h;
    for (;;) {
        if (h_abs < min_step)
            return err ? err : DP_TOO_SMALL;
        double tn = t + h_abs;
        if (tn > span)
            tn = span;
        double hs = tn - t, norm;
        q[4] = q5;
        err = dp_trial(p, T, y, hs, K, y_new, q, rtol, atol, &norm, &st[4]);
        if (!err && norm < 1.0) {
            int side_new = dp_side(p, q); /* q: the coordinates at y_new */
            if (side_new != *side)
                return 5;
            double factor = norm == 0.0 ? DP_MAX_FACTOR
                                        : fmin(DP_MAX_FACTOR,
                                               DP_SAFETY * pow(norm, -1.0 / 8.0));
            if (rejected && factor > 1.0)
                factor = 1.0;
            *h = hs * factor;
            *t_new = tn;
            *q5_new = q[4];
            st[6] = hs;
            return 0;
        }
        st[3] += 1;
        rejected = 1;
        h_abs = hs * (err ? DP_MIN_FACTOR
                          : fmax(DP_MIN_FACTOR, DP_SAFETY * pow(norm, -1.0 / 8.0)));
    }
}

/*
 * Integrate y (q5: its pitch) with constant torques T from local time st[0] to span, taking
 * at most max_steps accepted steps; t_abs is the absolute time at local time 0 (for the
 * smallest step).  Outputs: rows st[5].. of q_out, u_out (n_out x 8) receive the consistent
 * q, u at the sorted local times t_out[k] in [st[0], span] as they are passed (dense output).
 * st (in/out): [0] local time, [1] next step size (0: choose), [2] accepted steps,
 * [3] rejected steps, [4] derivative evaluations, [5] outputs written, [6] last step size.
 * y, q5 and st[0] always hold the last accepted state.  Returns 0 when span is reached,
 * DP_MORE (-1) after max_steps steps, else an error code.
 */
BS_API int bs_adaptive(const double *p, double *y, double *q5, const double *T, double span,
                       double t_abs, double rtol, double atol, long max_steps, const double *t_out,
                       long n_out, double *q_out, double *u_out, double *st)
{
    double K[DP_EXT][NY], y_new[NY], q[NQ] = {0};
    double t = st[0], h = st[1];
    int err;
    q[4] = *q5;
    st[4] += 1;
    if ((err = derivative(p, y, T, q, K[0])))
        return err;
    int side = dp_side(p, q);
    if (side == 0)
        return 2;
    for (long k = (long)st[5]; k < n_out && t_out[k] <= t; ++k) {
        if ((err = dp_output(p, y, *q5, q_out, u_out, k)))
            return err;
        st[5] = (double)(k + 1);
    }
    if (!(h > 0.0))
        h = dp_initial_step(p, T, y, K[0], span - t, q, rtol, atol, &st[4]);
    for (long s = 0; t < span; ++s) {
        if (s >= max_steps) {
            st[1] = h;
            return DP_MORE;
        }
        double t_new, q5_new = *q5;
        err = dp_accepted_step(p, T, y, t, span, t_abs, rtol, atol, K, y_new, &q5_new, &h,
                               &t_new, &side, st);
        if (!err)
            err = dp_outputs(p, T, y, y_new, *q5, t, t_new, K, t_out, n_out, q_out, u_out,
                             st);
        if (err) {
            st[1] = h;
            return err;
        }
        memcpy(y, y_new, sizeof y_new);
        memcpy(K[0], K[DP_STAGES], sizeof K[0]);
        *q5 = q5_new;
        t = st[0] = t_new;
        st[2] += 1;
    }
    st[1] = h;
    return 0;
}
