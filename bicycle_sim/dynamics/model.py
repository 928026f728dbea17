"""Symbolic derivation of the Carvallo-Whipple bicycle (Moore 2012 conventions).

This module follows the PyDy Carvallo-Whipple example (frames N, A, B, C, D, E, F;
coordinates q1..q8; speeds u1..u8; torques T4, T6, T7 with the example's signs) with two
corrections:

* u1 and u2 are the N1 and N2 components of the velocity of the *geometric* rear contact
  point (the point of the ground the rear wheel touches at this instant), so q1' = u1 and
  q2' = u2 follow the rolling wheel.  The no-slip constraints are written for the material
  points of the wheels that touch the ground.  (The example applies its no-slip constraint to
  q1', q2' themselves, which makes them zero, and then moves the contact at its initial speed.)
* Nothing is Baumgarte-stabilised: the derivation only provides the pieces that let the
  runtime integrate the independent states and solve pitch and the dependent speeds exactly.

The equations are derived for the *unconstrained* system (all eight speeds independent):

    M(q) u' = F(q, u, T)                          (8 equations, Kane's method)
    A(q) u = 0                                    (5 velocity constraints)
    A(q) u' + b(q, u) = 0,  b = (dA/dt) u         (their time derivative)
    h(q4, q5, q7) = 0                             (front contact on the ground)

and the runtime projects M u' = F onto the constraint null space numerically (Kane's
equations for a nonholonomic system are exactly that projection).  Keeping the elimination
numeric avoids the huge symbolic expressions (and the division by sin(steer)) of a symbolic
elimination, and makes derivation and compilation fast.

Only sympy is needed here; nothing in this module is imported at simulation run time when the
generated code is cached.
"""

import sympy as sm
import sympy.physics.mechanics as me

from bicycle_sim.dynamics.parameters import MOORE_PARAMETERS

#: Names of the eight coordinates and speeds in Moore's numbering (index i is q{i+1}).
COORDINATES = ('q1', 'q2', 'q3', 'q4', 'q5', 'q6', 'q7', 'q8')
SPEEDS = ('u1', 'u2', 'u3', 'u4', 'u5', 'u6', 'u7', 'u8')
INPUTS = ('T4', 'T6', 'T7')


#: Points whose positions the generated code evaluates (name: meaning).
POINTS = {
    'rear_contact': 'rear wheel contact point dn',
    'rear_wheel_centre': 'rear wheel centre do',
    'rear_frame_mass_centre': 'rear frame mass centre co',
    'steer_axis_point': 'point ce on the steer axis, d1 ahead of the rear wheel centre',
    'front_wheel_centre': 'front wheel centre fo',
    'front_frame_mass_centre': 'front frame mass centre eo',
    'front_contact': 'front wheel contact point fn',
}
#: Frames whose direction cosine matrices (N components of the frame's unit vectors, as
#: columns) the generated code evaluates.
FRAMES = ('C', 'D', 'E', 'F')


class ReferenceFrame(me.ReferenceFrame):
    """Reference frame with Moore's unit vector indices 1, 2, 3."""

    def __init__(self, name, **kwargs):
        kwargs.pop('indices', None)
        kwargs.pop('latexs', None)
        lab = name.lower()
        super().__init__(name, indices=('1', '2', '3'),
                         latexs=tuple(rf'\hat{{{lab}}}_{i}' for i in '123'), **kwargs)


class WhippleModel:
    """Symbolic Carvallo-Whipple model; see the module docstring for the formulation.

    Attributes after construction (sympy objects, with plain symbols for q, u and T):
    ``q``, ``u``, ``T``, ``p`` (parameter symbols in ``MOORE_PARAMETERS`` order),
    ``mass_matrix`` (8x8), ``forcing`` (8x1), ``constraint_matrix`` (5x8),
    ``constraint_bias`` (5x1), ``holonomic`` (scalar), ``holonomic_dq5`` (scalar),
    ``energy`` (scalar), ``points`` (name -> 3x1 N components), ``frames`` (name -> 3x3).
    """

    def __init__(self):
        self.p = sm.symbols(MOORE_PARAMETERS)
        par = dict(zip(MOORE_PARAMETERS, self.p))
        rf, rr = par['rf'], par['rr']
        d1, d2, d3 = par['d1'], par['d2'], par['d3']
        l1, l2, l3, l4 = par['l1'], par['l2'], par['l3'], par['l4']
        mc, md, me_, mf = par['mc'], par['md'], par['me'], par['mf']
        g = par['g']

        q = me.dynamicsymbols('q1:9')
        u = me.dynamicsymbols('u1:9')
        T4, T6, T7 = me.dynamicsymbols('T4 T6 T7')
        q1, q2, q3, q4, q5, q6, q7, q8 = q
        u1, u2, u3, u4, u5, u6, u7, u8 = u
        t = me.dynamicsymbols._t

        N, A, B, C, D, E, F = (ReferenceFrame(n) for n in 'NABCDEF')
        A.orient_axis(N, N['3'], q3)   # yaw
        B.orient_axis(A, A['1'], q4)   # roll
        C.orient_axis(B, B['2'], q5)   # pitch
        D.orient_axis(C, C['2'], q6)   # rear wheel rotation
        E.orient_axis(C, C['3'], q7)   # steer
        F.orient_axis(E, E['2'], q8)   # front wheel rotation
        A.set_ang_vel(N, u3 * N['3'])
        B.set_ang_vel(A, u4 * A['1'])
        C.set_ang_vel(B, u5 * B['2'])
        D.set_ang_vel(C, u6 * C['2'])
        E.set_ang_vel(C, u7 * C['3'])
        F.set_ang_vel(E, u8 * E['2'])

        o = me.Point('o')
        o.set_vel(N, 0)
        dn = o.locatenew('dn', q1 * N['1'] + q2 * N['2'])   # geometric rear contact
        dn.set_vel(N, u1 * N['1'] + u2 * N['2'])
        do = dn.locatenew('do', -rr * B['3'])
        # do is fixed in B relative to dn; B's angular velocity in N is u3 n3 + u4 a1.
        do.set_vel(N, dn.vel(N) + B.ang_vel_in(N).cross(-rr * B['3']))
        co = do.locatenew('co', l1 * C['1'] + l2 * C['3'])
        co.v2pt_theory(do, N, C)
        ce = do.locatenew('ce', d1 * C['1'])
        ce.v2pt_theory(do, N, C)
        fo = ce.locatenew('fo', d2 * E['3'] + d3 * E['1'])
        fo.v2pt_theory(ce, N, E)
        eo = fo.locatenew('eo', l3 * E['1'] + l4 * E['3'])
        eo.v2pt_theory(fo, N, E)
        # Geometric front contact point: lowest point of the front wheel rim.
        fn = fo.locatenew('fn', rf * E['2'].cross(A['3']).cross(E['2']).normalize())
        # Material points of the wheels at the contacts (these must not slip).
        dn_wheel = do.locatenew('dn_wheel', rr * B['3'])
        dn_wheel.v2pt_theory(do, N, D)
        fn_wheel = fo.locatenew('fn_wheel', fn.pos_from(fo))
        fn_wheel.v2pt_theory(fo, N, F)

        holonomic = fn.pos_from(dn).dot(A['3'])
        nonholonomic = [
            dn_wheel.vel(N).dot(A['1']),
            dn_wheel.vel(N).dot(A['2']),
            fn_wheel.vel(N).dot(A['1']),
            fn_wheel.vel(N).dot(A['2']),
            fn_wheel.vel(N).dot(A['3']),
        ]

        Ic = me.inertia(C, par['ic11'], par['ic22'], par['ic33'], 0, 0, par['ic31'])
        Id = me.inertia(C, par['id11'], par['id22'], par['id11'], 0, 0, 0)
        Ie = me.inertia(E, par['ie11'], par['ie22'], par['ie33'], 0, 0, par['ie31'])
        If = me.inertia(E, par['if11'], par['if22'], par['if11'], 0, 0, 0)
        bodies = [
            me.RigidBody('rear_frame', co, C, mc, (Ic, co)),
            me.RigidBody('rear_wheel', do, D, md, (Id, do)),
            me.RigidBody('front_frame', eo, E, me_, (Ie, eo)),
            me.RigidBody('front_wheel', fo, F, mf, (If, fo)),
        ]
        loads = [
            (co, mc * g * A['3']),
            (do, md * g * A['3']),
            (eo, me_ * g * A['3']),
            (fo, mf * g * A['3']),
            (C, T4 * A['1'] - T6 * B['2'] - T7 * C['3']),
            (D, T6 * C['2']),
            (E, T7 * C['3']),
        ]
        kane = me.KanesMethod(N, q_ind=q, u_ind=u,
                              kd_eqs=[qi.diff(t) - ui for qi, ui in zip(q, u)])
        kane.kanes_equations(bodies, loads)

        # Plain symbols for the generated code.
        qs = sm.symbols(COORDINATES)
        us = sm.symbols(SPEEDS)
        Ts = sm.symbols(INPUTS)
        to_plain = dict(zip(q, qs)) | dict(zip(u, us)) | dict(zip((T4, T6, T7), Ts))
        qdot_to_u = {qi.diff(t): ui for qi, ui in zip(q, u)}

        def plain(expr):
            return sm.sympify(expr).subs(qdot_to_u).xreplace(to_plain)

        self.q, self.u, self.T = qs, us, Ts
        self.mass_matrix = kane.mass_matrix.xreplace(to_plain)
        self.forcing = plain(kane.forcing)
        cons = sm.Matrix(nonholonomic)
        Amat = cons.jacobian(u)
        self.constraint_matrix = Amat.xreplace(to_plain)
        # b = (dA/dt) u, with q' = u for every coordinate.
        Au = self.constraint_matrix * sm.Matrix(us)
        self.constraint_bias = Au.jacobian(qs) * sm.Matrix(us)
        self.holonomic = plain(holonomic)
        self.holonomic_dq5 = self.holonomic.diff(qs[4])

        kinetic = sum(body.kinetic_energy(N) for body in bodies)
        # Gravity acts along +a3 (down): potential -m g (r . a3) for each mass centre.
        potential = -g * sum(body.mass * body.masscenter.pos_from(o).dot(A['3'])
                             for body in bodies)
        self.energy = plain(kinetic + potential)

        named = {'rear_contact': dn, 'rear_wheel_centre': do, 'rear_frame_mass_centre': co,
                 'steer_axis_point': ce, 'front_wheel_centre': fo,
                 'front_frame_mass_centre': eo, 'front_contact': fn}
        self.points = {name: plain(named[name].pos_from(o).to_matrix(N)) for name in POINTS}
        frames = {'C': C, 'D': D, 'E': E, 'F': F}
        self.frames = {name: plain(N.dcm(frames[name])) for name in FRAMES}
