"""When the node publishes what: simulation time on /clock, and never a stamp twice.

The state topics (``joint_states``, ``state``, ``pose``, ``odom``, ``markers``, ``/tf``) go out
at the publication ticks of :class:`bicycle_sim.loop.simulation.SimulationLoop`, the sensor
readings when they are due; :class:`Publication` adds the rules of simulation time:

* **/clock first**: before a message stamped later than the last /clock, /clock is published
  with the simulation time (every publication and sensor reading, so its rate is that of the
  fastest topic, and a node with ``use_sim_time`` never receives a stamp from its future);
  each time at most once.
* **No repeated stamps**: a publication tick at a clock whose state was already published (the
  bicycle paused, fallen, diverged, or a reset that kept the clock while nothing moves) sends
  nothing: no state topic, no /tf, no /clock.  The latched topics keep their last message
  (``state`` is one: a controller that starts while the simulation stands still gets the
  frozen state once; so that it is there, the state the simulation stands at goes to
  ``state``'s writer whether or not anyone subscribes, while moving only when somebody does);
  ``/diagnostics`` (1 Hz, wall clock) is the heartbeat, stamped with the latest simulation
  time published.  What a reset that keeps the clock changes while nothing
  moves is published with the next step.
* **A reset of the clock to 0** starts a new epoch: the stamps start again from 0, after
  /clock has jumped back (which makes tf2 buffers and RViz clear themselves, as on a reset of
  Gazebo's world), and ``/tf_static`` is published again with the first two publications of
  the epoch (a tf2 buffer cleared by the jump drops the static transforms too; the clock and
  the transforms are two topics, so the second copy comes after the jump, whichever the
  receiving node handles first).

Everything is recorded and served live (:class:`bicycle_sim.ros.outputs.Outputs`) as it is
published, so a recording has no repeated samples either.
"""

from bicycle_sim.interface import topics
from bicycle_sim.ros.messages import Snapshot

#: Publications of a new epoch (after a reset of the clock to 0) that republish /tf_static.
STATIC_AGAIN = 2


class Publication:
    """The node's publications of its ``loop`` through ``out`` (module docstring).

    ``messages``: the :class:`bicycle_sim.ros.messages.BicycleMessages`; ``lockstep``: the
    :class:`bicycle_sim.loop.driver.Lockstep` told of each state published, or None.
    """

    def __init__(self, out, messages, loop, lockstep=None):
        self._out, self._messages, self._loop, self._lockstep = out, messages, loop, lockstep
        self._clock = '/clock' in out
        self._state_ns = None    # the clock of the last state publication of this epoch
        self._clock_ns = None    # the last /clock published in this epoch
        self._static_due = 0     # publications still to republish /tf_static
        self._latched = False    # the last state publication reached state's writer
        #: The simulation time [ns] of the latest stamped message published (None: none yet
        #: in this epoch): the diagnostics' stamp.
        self.latest_ns = None

    def publish_state(self):
        """The state topics (and /clock first) at the loop's clock, unless that clock's state
        was published already (the loop's ``on_publish``: outside its lock).

        The state messages are built only when one of them is wanted (recorded, served live,
        subscribed or latched).  Recorded under the loop's lock, as events and commands are:
        the file has them in the order they happened.
        """
        out, loop = self._out, self._loop
        with loop.lock:
            clock_ns = loop.clock_ns
            if clock_ns == self._state_ns:   # nothing moved since: that stamp was sent
                if not loop.running and not self._latched:   # but not yet on DDS
                    self._latched = True
                    out.publishers['state'].publish(self._messages.update(
                        Snapshot(loop.sim, clock_ns), ['state'])['state'])
                return
            self._state_ns = self.latest_ns = clock_ns
            if self._lockstep is not None:
                self._lockstep.expect(clock_ns)
            messages = self._clock_messages(clock_ns)
            if self._static_due:
                self._static_due -= 1
                messages.append(('/tf_static', self._messages.static(clock_ns)['/tf_static']))
            wanted, subscribed = out.wanted(topics.STATE_TOPICS)
            if not loop.running:   # the state it stands at: latched, for late subscribers
                subscribed = dict(subscribed, state=True)
                wanted = wanted if 'state' in wanted else [*wanted, 'state']
            self._latched = subscribed.get('state', False)
            if wanted:   # else nobody would receive them
                messages += self._messages.update(Snapshot(loop.sim, clock_ns), wanted).items()
            messages = [(t, out.prepare(t, m, clock_ns)) for t, m in messages]
        for topic, payload in messages:
            out.deliver(topic, payload, clock_ns, subscribed.get(topic))
        out.broadcast_time(clock_ns)

    def send_reading(self, topic, data, clock_ns):
        """A sensor reading due at ``clock_ns`` (stamped when it was taken, before): /clock
        first if it has not reached ``clock_ns`` (under the loop's lock)."""
        for name, payload in self._clock_messages(clock_ns):
            self._out.send(name, payload, clock_ns)
        self.latest_ns = clock_ns
        self._out.send(topic, data, clock_ns)

    def _clock_messages(self, clock_ns):
        """[('/clock', its CDR bytes)] if /clock is published and not yet at ``clock_ns``."""
        if not self._clock or clock_ns == self._clock_ns:
            return []
        self._clock_ns = clock_ns
        return [('/clock', self._messages.clock_at(clock_ns))]

    def time_reset(self):
        """The clock was reset to 0 (under the loop's lock): a new epoch, whose stamps start
        again; its first publications carry /tf_static again."""
        self._state_ns = self._clock_ns = self.latest_ns = None
        self._static_due = STATIC_AGAIN

    def stamp_ns(self):
        """The diagnostics' stamp: the latest simulation time published (before anything is
        published, the loop's clock)."""
        with self._loop.lock:
            return self._loop.clock_ns if self.latest_ns is None else self.latest_ns

    def steer_limits(self, steer_limit, steer_effort):
        """Publish the robot description again with other steer joint limits; its text."""
        messages = self._messages
        description = messages.robot_description
        description.data = messages.robot.with_steer_limits(steer_limit, steer_effort).urdf()
        with self._loop.lock:
            self._out.send('robot_description', description, self._loop.clock_ns)
        return description.data
