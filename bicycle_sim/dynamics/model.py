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

from bicycle_sim.dynamics.tables import MOORE_PARAMETERS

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

    The derivation is staged like symbrim's ``WhippleBicycle``: parameters, frames and
    coordinates, kinematics (points and velocities), constraints, bodies and loads, and the
    equations of motion, each a method run once by the constructor in that order.

    Attributes after construction (sympy objects, with plain symbols for q, u and T):
    ``q``, ``u``, ``T``, ``p`` (parameter symbols in ``MOORE_PARAMETERS`` order),
    ``mass_matrix`` (8x8), ``forcing`` (8x1), ``constraint_matrix`` (5x8),
    ``constraint_bias`` (5x1), ``holonomic`` (scalar), ``holonomic_dq5`` (scalar),
    ``energy`` (scalar), ``points`` (name -> 3x1 N components), ``frames`` (name -> 3x3).
    """

    # Results (public; plain symbols, see the class docstring).
    p: tuple[sm.Symbol, ...]
    q: tuple[sm.Symbol, ...]
    u: tuple[sm.Symbol, ...]
    T: tuple[sm.Symbol, ...]
    mass_matrix: sm.Matrix
    forcing: sm.Matrix
    constraint_matrix: sm.Matrix
    constraint_bias: sm.Matrix
    holonomic: sm.Expr
    holonomic_dq5: sm.Expr
    energy: sm.Expr
    points: dict[str, sm.Matrix]
    frames: dict[str, sm.Matrix]

    # Stages (private; functions of time where they are dynamic).
    _par: dict[str, sm.Symbol]          # Moore parameter name -> its symbol
    _t: sm.Symbol                       # time
    _q_t: list[sm.Expr]                 # coordinates q1..q8 (t)
    _u_t: list[sm.Expr]                 # speeds u1..u8 (t)
    _T_t: tuple[sm.Expr, ...]           # torques T4, T6, T7 (t)
    _frame: dict[str, ReferenceFrame]   # N, A, ..., F (see _define_frames_and_coordinates)
    _point: dict[str, me.Point]         # o, dn, do, co, ce, fo, eo, fn, dn_wheel, fn_wheel
    _holonomic_t: sm.Expr               # a3 (down) component of fn from dn; 0 on the ground
    _nonholonomic_t: list[sm.Expr]      # contact point velocities that must vanish (t)
    _bodies: list[me.RigidBody]         # rear frame C, rear wheel D, front frame E, wheel F
    _loads: list[tuple[me.Point | ReferenceFrame, me.Vector]]   # gravity and the torques
    _kane: me.KanesMethod               # Kane's equations of the unconstrained system
    _to_plain: dict[sm.Expr, sm.Symbol]   # q, u, T (t) -> the plain symbols q, u, T
    _qdot_to_u: dict[sm.Expr, sm.Expr]    # q' -> u (the kinematic differential equations)

    def __init__(self) -> None:
        """Derive the model (takes seconds: Kane's method on the full system)."""
        self._define_parameters()
        self._define_frames_and_coordinates()
        self._define_kinematics()
        self._define_constraints()
        self._define_bodies()
        self._define_loads()
        self._form_equations()
        self._define_outputs()

    def _define_parameters(self) -> None:
        """Symbols of the 26 Moore parameters (``p``, in ``MOORE_PARAMETERS`` order)."""
        self.p = sm.symbols(MOORE_PARAMETERS)
        self._par = dict(zip(MOORE_PARAMETERS, self.p))

    def _define_frames_and_coordinates(self) -> None:
        """Coordinates, speeds and torques (functions of time) and the seven frames.

        N: Newtonian (ground) frame, n3 down; A: yaw frame, q3 about n3; B: roll frame, q4
        about a1; C: rear frame, pitch q5 about b2; D: rear wheel, q6 about c2; E: front frame,
        steer q7 about the steer axis c3; F: front wheel, q8 about e2.  The angular velocity
        of each frame relative to its parent is its speed (u3..u8) about the same axis.
        """
        self._q_t = me.dynamicsymbols('q1:9')
        self._u_t = me.dynamicsymbols('u1:9')
        self._T_t = tuple(me.dynamicsymbols('T4 T6 T7'))
        self._t = me.dynamicsymbols._t
        q1, q2, q3, q4, q5, q6, q7, q8 = self._q_t
        u1, u2, u3, u4, u5, u6, u7, u8 = self._u_t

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
        self._frame = {'N': N, 'A': A, 'B': B, 'C': C, 'D': D, 'E': E, 'F': F}

    def _define_kinematics(self) -> None:
        """Points and their velocities in N.

        o: fixed origin; dn: geometric rear contact point (q1, q2; velocity u1, u2); do: rear
        wheel centre; co: rear frame mass centre; ce: point of the steer axis d1 ahead of do;
        fo: front wheel centre; eo: front frame mass centre; fn: geometric front contact point
        (lowest point of the front wheel rim); dn_wheel, fn_wheel: the material points of the
        wheels at the contacts.
        """
        par, (q1, q2, *_), (u1, u2, *_) = self._par, self._q_t, self._u_t
        rf, rr = par['rf'], par['rr']
        d1, d2, d3 = par['d1'], par['d2'], par['d3']
        l1, l2, l3, l4 = par['l1'], par['l2'], par['l3'], par['l4']
        N, A, B, C, D, E, F = (self._frame[n] for n in 'NABCDEF')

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
        self._point = {'o': o, 'dn': dn, 'do': do, 'co': co, 'ce': ce, 'fo': fo, 'eo': eo,
                       'fn': fn, 'dn_wheel': dn_wheel, 'fn_wheel': fn_wheel}

    def _define_constraints(self) -> None:
        """The holonomic constraint (fn on the ground) and the five no-slip constraints.

        The no-slip constraints are the a1, a2 velocity components of both wheels' material
        contact points and the a3 (vertical) component of the front one.
        """
        N, A = self._frame['N'], self._frame['A']
        pt = self._point
        self._holonomic_t = pt['fn'].pos_from(pt['dn']).dot(A['3'])
        self._nonholonomic_t = [
            pt['dn_wheel'].vel(N).dot(A['1']),
            pt['dn_wheel'].vel(N).dot(A['2']),
            pt['fn_wheel'].vel(N).dot(A['1']),
            pt['fn_wheel'].vel(N).dot(A['2']),
            pt['fn_wheel'].vel(N).dot(A['3']),
        ]

    def _define_bodies(self) -> None:
        """The four rigid bodies with their masses and central inertias.

        The wheels are symmetric about their axles (third moment equal to the first); the
        frames have one product of inertia, in the plane of symmetry.
        """
        par, pt = self._par, self._point
        C, D, E, F = (self._frame[n] for n in 'CDEF')
        Ic = me.inertia(C, par['ic11'], par['ic22'], par['ic33'], 0, 0, par['ic31'])
        Id = me.inertia(C, par['id11'], par['id22'], par['id11'], 0, 0, 0)
        Ie = me.inertia(E, par['ie11'], par['ie22'], par['ie33'], 0, 0, par['ie31'])
        If = me.inertia(E, par['if11'], par['if22'], par['if11'], 0, 0, 0)
        co, do, eo, fo = pt['co'], pt['do'], pt['eo'], pt['fo']
        self._bodies = [
            me.RigidBody('rear_frame', co, C, par['mc'], (Ic, co)),
            me.RigidBody('rear_wheel', do, D, par['md'], (Id, do)),
            me.RigidBody('front_frame', eo, E, par['me'], (Ie, eo)),
            me.RigidBody('front_wheel', fo, F, par['mf'], (If, fo)),
        ]

    def _define_loads(self) -> None:
        """Gravity (along +a3, down) at the mass centres and the torques T4, T6, T7.

        T4 acts about a1 on the rear frame (from the ground); T6 between the rear frame and
        the rear wheel about c2; T7 between the rear and front frames about c3.
        """
        par, pt, g = self._par, self._point, self._par['g']
        A, B, C, D, E = (self._frame[n] for n in 'ABCDE')
        T4, T6, T7 = self._T_t
        self._loads = [
            (pt['co'], par['mc'] * g * A['3']),
            (pt['do'], par['md'] * g * A['3']),
            (pt['eo'], par['me'] * g * A['3']),
            (pt['fo'], par['mf'] * g * A['3']),
            (C, T4 * A['1'] - T6 * B['2'] - T7 * C['3']),
            (D, T6 * C['2']),
            (E, T7 * C['3']),
        ]

    def _form_equations(self) -> None:
        """Kane's equations of the unconstrained system and the constraint matrices.

        Sets ``q``, ``u``, ``T``, ``mass_matrix``, ``forcing``, ``constraint_matrix``,
        ``constraint_bias``, ``holonomic`` and ``holonomic_dq5`` (plain symbols).
        """
        q, u, t = self._q_t, self._u_t, self._t
        self._kane = me.KanesMethod(self._frame['N'], q_ind=q, u_ind=u,
                                    kd_eqs=[qi.diff(t) - ui for qi, ui in zip(q, u)])
        self._kane.kanes_equations(self._bodies, self._loads)

        # Plain symbols for the generated code.
        qs = sm.symbols(COORDINATES)
        us = sm.symbols(SPEEDS)
        Ts = sm.symbols(INPUTS)
        self._to_plain = dict(zip(q, qs)) | dict(zip(u, us)) | dict(zip(self._T_t, Ts))
        self._qdot_to_u = {qi.diff(t): ui for qi, ui in zip(q, u)}

        self.q, self.u, self.T = qs, us, Ts
        self.mass_matrix = self._kane.mass_matrix.xreplace(self._to_plain)
        self.forcing = self._plain(self._kane.forcing)
        cons = sm.Matrix(self._nonholonomic_t)
        Amat = cons.jacobian(u)
        self.constraint_matrix = Amat.xreplace(self._to_plain)
        # b = (dA/dt) u, with q' = u for every coordinate.
        Au = self.constraint_matrix * sm.Matrix(us)
        self.constraint_bias = Au.jacobian(qs) * sm.Matrix(us)
        self.holonomic = self._plain(self._holonomic_t)
        self.holonomic_dq5 = self.holonomic.diff(qs[4])

    def _define_outputs(self) -> None:
        """The total energy and the positions and orientations the generated code reports.

        Sets ``energy`` (kinetic plus gravitational potential, zero with all mass centres on
        the ground), ``points`` (:data:`POINTS`) and ``frames`` (:data:`FRAMES`).
        """
        N, A, pt, bodies = self._frame['N'], self._frame['A'], self._point, self._bodies
        kinetic = sum(body.kinetic_energy(N) for body in bodies)
        # Gravity acts along +a3 (down): potential -m g (r . a3) for each mass centre.
        potential = -self._par['g'] * sum(body.mass * body.masscenter.pos_from(pt['o']).dot(
            A['3']) for body in bodies)
        self.energy = self._plain(kinetic + potential)

        named = {'rear_contact': 'dn', 'rear_wheel_centre': 'do', 'rear_frame_mass_centre': 'co',
                 'steer_axis_point': 'ce', 'front_wheel_centre': 'fo',
                 'front_frame_mass_centre': 'eo', 'front_contact': 'fn'}
        self.points = {name: self._plain(pt[named[name]].pos_from(pt['o']).to_matrix(N))
                       for name in POINTS}
        self.frames = {name: self._plain(N.dcm(self._frame[name])) for name in FRAMES}

    def _plain(self, expr: sm.Basic) -> sm.Basic:
        """Return ``expr`` with q' replaced by u and q, u, T by plain symbols.

        The derivatives q' occur as whole subtrees, so the structural ``xreplace`` gives the
        same expressions as ``subs`` in a fraction of the time (``subs`` took two thirds of the
        derivation); anything else that is differentiated (a second derivative) takes
        ``subs``."""
        expr = sm.sympify(expr).xreplace(self._qdot_to_u)
        if expr.has(sm.Derivative):
            expr = expr.subs(self._qdot_to_u)
        return expr.xreplace(self._to_plain)
