/*
 * The batch engine: many bicycles with one parameter set, stepped in one C call
 * (bicycle_sim.dynamics.batch.BatchSimulator binds it with ctypes, which releases the GIL,
 * so Python threads can step disjoint slices of members at the same time).
 *
 * Concatenated after runtime.c: each member's step is bs_step's algorithm with the same
 * functions (derivative, derivative_amp, bs_solve_pitch, accuracy_lost, full_state) in the
 * same order of operations, so a member equals a Simulator run bit for bit; the only addition
 * is the fall check after every step.  Member i's arrays: y + NY i, q5 + i, T + NT i,
 * q + NQ i, u + NQ i; steps[i], error[i], fallen[i].
 */

#define NT 3 /* torques T4, T6, T7 */

/* RK4 steps of one member as bs_step, checking the fall after every step; return the error
 * code (0 also when it fell; *fell then says so).  q_out, u_out: the consistent state at the
 * end (unchanged if it cannot be evaluated after a failure). */
static int batch_member(const double *p, double *y, double *q5, const double *T, double dt,
                        long n, double fall_angle, double steer_limit, long long *steps,
                        unsigned char *fell, double *q_out, double *u_out)
{
    double q[NQ] = {0};
    double k1[NY], k2[NY], k3[NY], k4[NY], k5[NY], yt[NY];
    int err = 0;
    for (long s = 0; s < n; ++s) {
        if (s == 0) { /* later steps: k1 (and q) from the previous step's k5 */
            q[4] = *q5;
            if ((err = derivative(p, y, T, q, k1)))
                break;
        }
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k1[i];
        if ((err = derivative(p, yt, T, q, k2)))
            break;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + 0.5 * dt * k2[i];
        if ((err = derivative(p, yt, T, q, k3)))
            break;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt * k3[i];
        if ((err = derivative(p, yt, T, q, k4)))
            break;
        for (int i = 0; i < NY; ++i)
            yt[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        for (int i = 0; i < 7; ++i)
            q[YQ[i]] = yt[i];
        if ((err = bs_solve_pitch(p, q)))
            break;
        int finite = 1;
        for (int i = 0; i < NY; ++i)
            if (!isfinite(yt[i]))
                finite = 0;
        if (!finite) {
            err = 4;
            break;
        }
        double q5_new = q[4], amp;
        err = derivative_amp(p, yt, T, q, k5, &amp);
        if (!err && accuracy_lost(k4, k5, yt, dt, amp)) {
            err = 5;
            break;
        }
        memcpy(y, yt, sizeof yt);
        *q5 = q5_new;
        ++*steps;
        if (err) /* the new state is taken; it cannot be evaluated */
            break;
        /* The fall rule of bicycle_sim.loop.simulation: roll y[3] = q4, steer y[5] = q7. */
        if (fabs(y[3]) > fall_angle || fabs(y[5]) > steer_limit) {
            *fell = 1;
            break;
        }
        memcpy(k1, k5, sizeof k5);
    }
    /* Consistent coordinates and speeds at the last good state. */
    double qc[NQ] = {0}, uc[NQ];
    constraint_solution cs;
    qc[4] = *q5;
    if (!full_state(p, y, qc, uc, &cs)) {
        memcpy(q_out, qc, sizeof qc);
        memcpy(u_out, uc, sizeof uc);
    }
    return err;
}

/*
 * Advance every member of [first, last) that has neither fallen nor failed (error 0) by n
 * steps of dt with its constant torques; a member that falls or fails stops there (error[i]
 * its code).  Return the number of members that stopped in this call.
 */
long bs_batch_step(const double *p, long first, long last, double *y, double *q5,
                   const double *T, double dt, long n, double fall_angle, double steer_limit,
                   long long *steps, int *error, unsigned char *fallen, double *q, double *u)
{
    long stopped = 0;
    for (long i = first; i < last; ++i) {
        if (fallen[i] || error[i])
            continue;
        error[i] = batch_member(p, y + NY * i, q5 + i, T + NT * i, dt, n, fall_angle,
                                steer_limit, steps + i, fallen + i, q + NQ * i, u + NQ * i);
        stopped += fallen[i] || error[i];
    }
    return stopped;
}
