"""The node's simulation control by the ROS standard: simulation_interfaces (relative names).

One simulator per namespace, one entity ``bicycle`` (base_link: the rear frame at the rear
wheel centre, README "Seeing the bicycle").  All refusals answer with a one-line
``error_message`` naming the value and what is allowed.

``get_simulator_features``  exactly the features below; no spawn formats.
``reset_simulation``  SCOPE_DEFAULT / SCOPE_ALL: initial conditions and clock 0; SCOPE_TIME
    alone: clock 0, the state kept; SCOPE_STATE alone: initial conditions, the clock goes on;
    SCOPE_SPAWNED alone: FEATURE_UNSUPPORTED (nothing is spawned; with other bits ignored).
    Ends a grant of steps in progress (its caller is told).  Paused or playing is kept.
``get_simulation_state`` / ``set_simulation_state``  PLAYING, PAUSED, STOPPED (paused and
    reset with the clock at 0, reported until played, paused or stepped), QUITTING (answers
    OK, pauses, the node exits with status 0 after QUIT_DELAY).  A bicycle stopped by a fall
    (``on_fall: stop``) or a failed integration is PAUSED (the clock stands, the state is
    kept: the standard's meaning; STOPPED would be reset), with the reason in
    ``result.error_message``; it plays again after a reset unless it was paused.  PLAYING is
    then refused (STATE_TRANSITION_ERROR: reset it first); PAUSED pauses it for good (a reset
    keeps it paused).  The state already held: ALREADY_IN_TARGET_STATE; NO_WORLD,
    LOADING_WORLD: FEATURE_UNSUPPORTED.
``step_simulation``, action ``simulate_steps``  exactly ``steps`` steps while paused (the
    clock advances by steps / rate_hz), answered when they are done; feedback every
    FEEDBACK_PERIOD of wall time, cancellable (the goal ends canceled after the steps taken).
    Refused with RESULT_OPERATION_FAILED when playing (StepSimulation.srv says so) or for 0
    steps, with RESULT_INCORRECT_STATE (the simulator in a state the call cannot be made in)
    when fallen or diverged, while another grant runs or while quitting; interrupted (a fall,
    a reset, a resume): OPERATION_FAILED.
``get_entities``  ``bicycle`` (CATEGORY_ROBOT) if it matches the name filter (a whole-name
    regular expression, as Gazebo) and the categories; tags or bounds: FEATURE_UNSUPPORTED.
``get_entity_state``  in the fixed frame at the simulation clock: base_link's pose (= the
    ``pose`` topic), its twist observed in the fixed frame (the ``odom`` twist rotated by the
    base rotation) and its acceleration (of the rear wheel centre; of the rear frame), exact:
    the complex-step derivative of the twist along q' = u, u' = the accelerations with the
    torque commands in effect.
``set_entity_state``  x, y, yaw and roll from the pose, the forward speed and roll rate
    from the twist; steer, steer rate and the wheel angles stay; the pitch and the axle height
    are solved (the given ones within entity_state's PITCH_ and HEIGHT_TOLERANCE), the other
    rates must be given as they follow (TOLERANCE), else OPERATION_FAILED naming them; the
    acceleration is ignored.
    It counts as a reset (commands cleared, no longer fallen), keeps the clock, takes effect
    between two steps (also while playing or during a grant, which goes on from it) and puts
    the yaw on the turn nearest the current one.

Waiting for steps: the step service and the action's execute callback are coroutines in a
ReentrantCallbackGroup (a mutually exclusive group stays taken while its callback waits, which
would stop the node's other callbacks) awaiting a future that :meth:`SimulationControl.
steps_done` completes from the stepping thread; rclpy 7.1's Future does not wake the executor
then, so steps_done triggers a guard condition that does.
"""

import re

import numpy as np
from rclpy.action import ActionServer, CancelResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.task import Future
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import (Bounds, EntityCategory, Result, SimulationState,
                                       SimulatorFeatures)
from simulation_interfaces.srv import (GetEntities, GetEntityState, GetSimulationState,
                                       GetSimulatorFeatures, ResetSimulation, SetEntityState,
                                       SetSimulationState, StepSimulation)

from bicycle_sim.dynamics import names as n
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.entity_state import base_acceleration, base_twist, solve_state
from bicycle_sim.interface.robot import ROBOT_NAME
from bicycle_sim.ros.messages import stamp

ENTITY = ROBOT_NAME
FEEDBACK_PERIOD = 0.05   # s of wall time between simulate_steps feedbacks
QUIT_DELAY = 0.2         # s of wall time from the QUITTING answer to on_quit()
FEATURES = (SimulatorFeatures.ENTITY_CATEGORIES, SimulatorFeatures.ENTITY_STATE_GETTING,
            SimulatorFeatures.ENTITY_STATE_SETTING, SimulatorFeatures.SIMULATION_RESET,
            SimulatorFeatures.SIMULATION_RESET_TIME, SimulatorFeatures.SIMULATION_RESET_STATE,
            SimulatorFeatures.SIMULATION_STATE_GETTING,
            SimulatorFeatures.SIMULATION_STATE_SETTING, SimulatorFeatures.SIMULATION_STATE_PAUSE,
            SimulatorFeatures.STEP_SIMULATION_SINGLE, SimulatorFeatures.STEP_SIMULATION_MULTIPLE,
            SimulatorFeatures.STEP_SIMULATION_ACTION)
CUSTOM_INFO = ('bicycle_sim: one Carvallo-Whipple bicycle, entity "bicycle" (base_link: the rear '
               'frame at the rear wheel centre); set_entity_state honours position, yaw, roll, '
               'forward speed and roll rate, the rest follows from the rolling constraints '
               '(README "Seeing the bicycle", "Simulation control").')
STATE_NAMES = {SimulationState.STATE_STOPPED: 'STATE_STOPPED',
               SimulationState.STATE_PLAYING: 'STATE_PLAYING',
               SimulationState.STATE_PAUSED: 'STATE_PAUSED',
               SimulationState.STATE_QUITTING: 'STATE_QUITTING'}
_OK, _FAILED = Result.RESULT_OK, Result.RESULT_OPERATION_FAILED
_INCORRECT_STATE = Result.RESULT_INCORRECT_STATE


def _result(code=_OK, message=''):
    return Result(result=code, error_message=message)


class _Grant:
    """Steps granted for a request: its future, the count asked, its owner (a goal handle or
    None for the service) and why it was interrupted."""

    def __init__(self, steps, owner):
        self.future, self.steps, self.owner, self.reason = Future(), steps, owner, None


class SimulationControl:
    """The simulation_interfaces services and action of the node (module docstring)."""

    def __init__(self, node, loop, robot, frame_id, on_quit):
        self._node, self._loop, self._robot = node, loop, robot
        self._frame_id, self._on_quit = frame_id, on_quit
        self._rr = robot.parameters['rr']
        sim = loop.sim
        self._scratch = Simulator(sim.parameters, dt=sim.dt, backend=sim.backend)
        self._grant = None
        self._stopped = self._quitting = False
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._quit_timer = None
        group = self._group = ReentrantCallbackGroup()   # awaiting callbacks block nothing
        # Triggered from the stepping thread when a grant ends: wakes the executor, which then
        # resumes the callback awaiting the grant's future.
        self._wake = node.create_guard_condition(lambda: None, callback_group=group)
        for kind, name, callback in (
                (GetSimulatorFeatures, 'get_simulator_features', self._on_features),
                (ResetSimulation, 'reset_simulation', self._on_reset),
                (GetSimulationState, 'get_simulation_state', self._on_get_state),
                (SetSimulationState, 'set_simulation_state', self._on_set_state),
                (StepSimulation, 'step_simulation', self._on_step),
                (GetEntities, 'get_entities', self._on_entities),
                (GetEntityState, 'get_entity_state', self._on_get_entity),
                (SetEntityState, 'set_entity_state', self._on_set_entity)):
            node.create_service(kind, name, callback, callback_group=group)
        self._action = ActionServer(node, SimulateSteps, 'simulate_steps', self._execute,
                                    callback_group=group, cancel_callback=self._on_cancel)

    def destroy(self):
        """Destroy the action server (the services go with the node)."""
        self._action.destroy()

    # ------------------------------------------------------------------------------------
    # steps

    def _begin(self, steps, owner):
        """Grant ``steps``: return (the _Grant, None) or (None, the refusal Result)."""
        loop = self._loop
        with loop.lock:
            code, why = _INCORRECT_STATE, (
                'the simulator is quitting' if self._quitting
                else f'{loop.stop_reason}: reset it first' if loop.stopped
                else f'{loop.granted} steps of an earlier request are still to be taken: '
                     'wait for them or cancel them' if loop.granting else None)
            if why is None:   # the loop refuses steps unless paused (and 0 steps)
                grant = _Grant(steps, owner)
                try:
                    loop.grant(steps)
                except ValueError as exc:
                    code, why = _FAILED, str(exc)
                else:
                    self._grant, self._stopped = grant, False
                    return grant, None
        return None, _result(code, f'{steps} steps refused: {why}')

    def steps_done(self, taken, cancelled):
        """``loop.on_steps_done`` (the stepping thread): complete the grant's future."""
        loop = self._loop
        with loop.lock:
            grant, self._grant = self._grant, None
            if grant is None:
                return
            cancelled = cancelled and taken < grant.steps   # all taken: done, not cancelled
            if taken == grant.steps:
                why = None
            elif cancelled:
                why = 'interrupted: ' + (grant.reason or 'the simulation was resumed')
            elif loop.fallen:
                why = f'the bicycle fell ({loop.fall_text(float(loop.sim.q[n.ROLL]))})'
            else:
                why = f'the integration failed ({loop.error})'
        grant.future.set_result((taken, cancelled, why))
        self._wake.trigger()

    def _interrupt(self, reason):
        """End a grant in progress (its caller is told ``reason``)."""
        with self._loop.lock:
            if self._grant is not None:
                self._grant.reason = reason
                self._loop.cancel_grant()

    @staticmethod
    def _outcome(steps, taken, why):
        return _result() if why is None else _result(_FAILED,
                                                     f'{taken} of {steps} steps taken: {why}')

    async def _on_step(self, request, response):
        grant, response.result = self._begin(int(request.steps), None)
        if grant is not None:
            taken, _, why = await grant.future
            response.result = self._outcome(grant.steps, taken, why)
        return response

    async def _execute(self, goal_handle):
        steps, result = int(goal_handle.request.steps), SimulateSteps.Result()
        if goal_handle.is_cancel_requested:
            goal_handle.canceled()
            result.result = _result(_FAILED, f'0 of {steps} steps taken: cancelled')
            return result
        grant, result.result = self._begin(steps, goal_handle)
        if grant is None:
            goal_handle.abort()
            return result
        self._feedback(goal_handle, 0, steps)
        timer = self._node.create_timer(FEEDBACK_PERIOD, lambda: self._progress(grant),
                                        callback_group=self._group, clock=self._steady)
        try:
            taken, cancelled, why = await grant.future
        finally:
            self._node.destroy_timer(timer)
        self._feedback(goal_handle, taken, steps - taken)
        result.result = self._outcome(steps, taken, why)
        if cancelled and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif result.result.result == _OK:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    def _progress(self, grant):
        with self._loop.lock:
            if self._grant is not grant:
                return
            taken = self._loop.granted_taken
        # Of the goal's steps, not the loop's grant: a cancel zeroes that before the goal ends.
        self._feedback(grant.owner, taken, grant.steps - taken)

    @staticmethod
    def _feedback(goal_handle, completed, remaining):
        goal_handle.publish_feedback(SimulateSteps.Feedback(completed_steps=completed,
                                                            remaining_steps=remaining))

    def _on_cancel(self, goal_handle):
        with self._loop.lock:
            if self._grant is not None and self._grant.owner is goal_handle:
                self._grant.reason = 'the goal was cancelled'
                self._loop.cancel_grant()
        return CancelResponse.ACCEPT

    # ------------------------------------------------------------------------------------
    # simulation state

    def _on_features(self, request, response):
        response.features = SimulatorFeatures(features=list(FEATURES), spawn_formats=[],
                                              custom_info=CUSTOM_INFO)
        return response

    def _on_reset(self, request, response):
        scope, loop = request.scope, self._loop
        if scope == ResetSimulation.Request.SCOPE_DEFAULT:
            scope = ResetSimulation.Request.SCOPE_ALL
        time, state = (bool(scope & ResetSimulation.Request.SCOPE_TIME),
                       bool(scope & ResetSimulation.Request.SCOPE_STATE))
        if not (time or state):
            response.result = _result(Result.RESULT_FEATURE_UNSUPPORTED, (
                f'scope {scope}: nothing is spawned; give SCOPE_DEFAULT, SCOPE_ALL, SCOPE_TIME '
                'or SCOPE_STATE (bits 1 and 2)'))
            return response
        self._interrupt('the simulation was reset')
        try:
            with loop.lock:
                if state:
                    loop.reset(time=time)
                else:
                    loop.set_state(loop.sim.q, loop.sim.u, time=True)
        except ValueError as exc:
            response.result = _result(_FAILED, f'reset failed: {exc}')
            return response
        response.result = _result()
        return response

    def _state(self):
        if self._quitting:
            return SimulationState.STATE_QUITTING
        if self._loop.stopped:   # the clock stands at the fall until a reset
            return SimulationState.STATE_PAUSED
        if not self._loop.paused:
            self._stopped = False
            return SimulationState.STATE_PLAYING
        return SimulationState.STATE_STOPPED if self._stopped else SimulationState.STATE_PAUSED

    def _on_get_state(self, request, response):
        with self._loop.lock:
            state, why = self._state(), self._loop.stop_reason
        response.state.state = state
        response.result = _result(message='' if why is None or self._quitting else (
            f'{why}; it stays paused until a reset (reset, reset_simulation, set_entity_state)'))
        return response

    def _on_set_state(self, request, response):
        target, current, loop = request.state.state, self._state(), self._loop
        codes = SetSimulationState.Response
        if target not in STATE_NAMES:
            response.result = _result(Result.RESULT_FEATURE_UNSUPPORTED, (
                f'state {target} cannot be set: give STATE_STOPPED (0), STATE_PLAYING (1), '
                'STATE_PAUSED (2) or STATE_QUITTING (3); the world is always loaded'))
        elif self._loop.stopped and not self._quitting and target in (
                SimulationState.STATE_PLAYING, SimulationState.STATE_PAUSED):
            response.result = self._stopped_transition(target)
        elif target == current:
            response.result = _result(codes.ALREADY_IN_TARGET_STATE,
                                      f'already in {STATE_NAMES[target]}')
        elif self._quitting:
            response.result = _result(codes.INCORRECT_TRANSITION, 'the simulator is quitting')
        else:
            response.result = self._transition(target)
            if response.result.result == _OK:
                self._node.get_logger().info(
                    f'{STATE_NAMES[current]} -> {STATE_NAMES[target]} at clock '
                    f'{loop.clock_ns * 1e-9:.6f} s')
        return response

    def _stopped_transition(self, target):
        """PLAYING or PAUSED asked of a bicycle stopped by a fall or a failed integration."""
        loop = self._loop
        if target == SimulationState.STATE_PLAYING:
            return _result(SetSimulationState.Response.STATE_TRANSITION_ERROR,
                           f'cannot play: {loop.stop_reason}; reset it first (reset, '
                           'reset_simulation or set_entity_state)')
        if loop.paused:
            return _result(SetSimulationState.Response.ALREADY_IN_TARGET_STATE,
                           f'already in STATE_PAUSED ({loop.stop_reason})')
        loop.pause(True)   # paused for good: a reset now keeps it paused
        return _result()

    def _transition(self, target):
        loop = self._loop
        if target == SimulationState.STATE_PLAYING:
            self._interrupt('the simulation was played')
            loop.pause(False)
        elif target == SimulationState.STATE_PAUSED:
            loop.pause(True)
        else:   # STOPPED or QUITTING: stop (a grant in progress ends) and pause
            self._interrupt('the simulation was ' + (
                'stopped' if target == SimulationState.STATE_STOPPED else 'quit'))
            loop.pause(True)
        self._stopped = False
        if target == SimulationState.STATE_STOPPED:
            try:
                loop.reset(time=True)
            except ValueError as exc:
                return _result(SetSimulationState.Response.STATE_TRANSITION_ERROR,
                               f'the reset of STATE_STOPPED failed: {exc}')
            self._stopped = True
        elif target == SimulationState.STATE_QUITTING:
            self._quitting = True
            self._quit_timer = self._node.create_timer(QUIT_DELAY, self._quit,
                                                       callback_group=self._group,
                                                       clock=self._steady)
        return _result()

    def _quit(self):
        self._quit_timer.cancel()
        self._on_quit()

    # ------------------------------------------------------------------------------------
    # the entity

    def _on_entities(self, request, response):
        filters = request.filters
        if filters.tags.tags:
            response.result = _result(Result.RESULT_FEATURE_UNSUPPORTED,
                                      'tag filters are not supported (ENTITY_TAGS): the '
                                      'bicycle has no tags, leave filters.tags empty')
            return response
        if filters.bounds.type != Bounds.TYPE_EMPTY or filters.bounds.points:
            response.result = _result(Result.RESULT_FEATURE_UNSUPPORTED,
                                      'bounds filters are not supported: leave filters.bounds '
                                      'empty (TYPE_EMPTY, no points)')
            return response
        try:
            matches = not filters.filter or re.fullmatch(filters.filter, ENTITY) is not None
        except re.error as exc:
            response.result = _result(_FAILED, f'filters.filter {filters.filter!r} is not a '
                                      f'valid regular expression: {exc}')
            return response
        categories = [c.category for c in filters.categories]
        if categories and EntityCategory.CATEGORY_ROBOT not in categories:
            matches = False
        response.entities = [ENTITY] if matches else []
        response.result = _result()
        return response

    def _unknown(self, entity):
        return _result(Result.RESULT_NOT_FOUND,
                       f'no entity {entity!r}: the one entity is {ENTITY!r}')

    def _on_get_entity(self, request, response):
        if request.entity != ENTITY:
            response.result = self._unknown(request.entity)
            return response
        loop, sim = self._loop, self._loop.sim
        try:
            with loop.lock:
                q, u, clock_ns = sim.q, sim.u, loop.clock_ns
                torques = rc.torques_from_commands(*loop.commands.active(clock_ns)[0])
                ud = sim.accelerations(*torques)
                position, quaternion = self._robot.base_pose(sim.points(), sim.body_poses())
        except IntegrationError as exc:   # the state has diverged
            response.result = _result(_FAILED, f'the accelerations cannot be evaluated: {exc}')
            return response
        state = response.state
        state.header.frame_id, state.header.stamp = self._frame_id, stamp(clock_ns)
        p, o = state.pose.position, state.pose.orientation
        p.x, p.y, p.z = map(float, position)
        o.x, o.y, o.z, o.w = map(float, quaternion)
        for vectors, values in (((state.twist.linear, state.twist.angular),
                                 base_twist(q, u, self._rr)),
                                ((state.acceleration.linear, state.acceleration.angular),
                                 base_acceleration(q, u, ud, self._rr))):
            for vector, value in zip(vectors, values):
                vector.x, vector.y, vector.z = map(float, value)
        response.result = _result()
        return response

    def _on_set_entity(self, request, response):
        if request.entity != ENTITY:
            response.result = self._unknown(request.entity)
            return response
        state = request.state
        if state.header.frame_id not in ('', self._frame_id):
            response.result = _result(_FAILED, (
                f'header.frame_id {state.header.frame_id!r}: give the fixed frame '
                f'{self._frame_id!r} (or "" for it)'))
            return response
        pose, twist = state.pose, state.twist
        vector = [(v.x, v.y, v.z) for v in (pose.position, twist.linear, twist.angular)]
        o = pose.orientation
        loop = self._loop
        try:
            with loop.lock:
                q, u = solve_state(self._scratch, loop.sim.q, loop.sim.u, np.array(vector[0]),
                                   np.array([o.x, o.y, o.z, o.w]), np.array(vector[1]),
                                   np.array(vector[2]), self._rr, self._robot.nominal_pitch)
                loop.set_state(q, u)
        except ValueError as exc:
            response.result = _result(_FAILED, f'state of {ENTITY!r} refused: {exc}')
            return response
        self._stopped = False
        response.result = _result()
        return response
