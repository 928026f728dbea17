/*
 * The sensors' exact values (bicycle_sim.dynamics.imu).  Appended after runtime.c (whose
 * static full_state and accelerations it uses) and the generated expr_imu.
 *
 * bs_imu: at the consistent state (q, u) with torques T, the accelerations ud[8] and
 * out[0..2] the rear frame's angular velocity in N, out[3..5] the specific force (the
 * acceleration in N minus gravity) of the point do + s1 c1 + s2 c2 + s3 c3, both in rear
 * frame (C) components.  q[4] is the Newton start of the pitch.  Return codes as bs_evaluate.
 */
BS_API int bs_imu(const double *p, const double *q, const double *u, const double *T,
                  const double *s, double *ud, double *out)
{
    double y[NY], qc[NQ] = {0}, uc[NQ];
    constraint_solution cs;
    for (int i = 0; i < 7; ++i)
        y[i] = q[YQ[i]];
    for (int k = 0; k < NI; ++k)
        y[7 + k] = u[IND[k]];
    qc[4] = q[4];
    int err = full_state(p, y, qc, uc, &cs);
    if (err)
        return err;
    err = accelerations(p, qc, uc, T, &cs, ud);
    if (err)
        return err;
    expr_imu(p, qc, uc, ud, s, out, out + 3);
    return 0;
}
