"""A live Foxglove WebSocket view of the simulator: CDR topics out, torque commands in.

:class:`FoxgloveView` serves topics given as ``(topic, msgtype, ros2msg definition)`` with the
Foxglove SDK (``foxglove-sdk``) on a WebSocket port: the Foxglove app connects to
``ws://HOST:PORT`` (subprotocol ``foxglove.sdk.v1``, the renamed ``foxglove.websocket.v1``)
and subscribes.  It works on the CDR bytes that ``rclpy.serialization.serialize_message``
gives, so this module needs no ROS install and imports no rclpy.

- Latched topics (``latched=``): the last payload is kept and logged again when a client
  subscribes.  The SDK's Python API cannot address one client (``Channel.log`` takes a sink id,
  but :class:`foxglove.websocket.Client` carries no sink id), so the copy goes to every client
  subscribed to that channel: those already subscribed see the last message once more.
- Client publishing (``command_topics=``): a client may advertise ``std_msgs/msg/Float64``
  channels in ``cdr`` on the command topics; each message is decoded and passed to
  ``on_command(topic, value)`` from the server's thread.  Anything else is dropped with a
  warning (``on_warning``, also sent to the clients as a status message).
- Parameters: served read-only (a client's set is refused with a warning).
- Time: with ``clock=True`` (the default) the log time of each published message, when it
  advances, is broadcast as the server time, so the app's clock follows the simulation clock.
"""

import logging
import math
import os
import struct
import threading
import time

from bicycle_sim.errors import missing_dependency

try:
    import foxglove
    from foxglove.websocket import Capability, ServerListener
except ImportError as exc:   # one line naming the group (the node reports it at start-up)
    raise missing_dependency('the live Foxglove view (foxglove_port)', 'foxglove',
                             exc) from None

COMMAND_SCHEMA = 'std_msgs/msg/Float64'
MESSAGE_ENCODING = 'cdr'
SCHEMA_ENCODING = 'ros2msg'
#: CDR encapsulation identifiers (second byte, the first is 0) -> struct byte order.  XCDR1
#: plain (0x00 BE, 0x01 LE) and XCDR2 plain (0x06 BE, 0x07 LE): a lone float64 sits at offset
#: 4 in all four (alignment counts from the end of the 4-byte header).
CDR_BYTE_ORDER = {0x00: '>', 0x01: '<', 0x06: '>', 0x07: '<'}
FLOAT64_CDR_SIZE = 12
#: /proc/net/tcp socket states.
ESTABLISHED, LISTENING = '01', '0A'
#: How long close() waits for the SDK to close the listening socket [s].
CLOSE_TIMEOUT = 5.0

_LOG = logging.getLogger(__name__)


def decode_float64(data):
    """The value of a std_msgs/msg/Float64 in CDR; ValueError (one line) when it is not one."""
    data = bytes(data)
    if len(data) != FLOAT64_CDR_SIZE:
        raise ValueError(f'{len(data)} bytes, a CDR std_msgs/msg/Float64 has '
                         f'{FLOAT64_CDR_SIZE}')
    if data[0] != 0 or data[1] not in CDR_BYTE_ORDER:
        raise ValueError(f'unknown CDR encapsulation {data[:2].hex()}')
    (value,) = struct.unpack(CDR_BYTE_ORDER[data[1]] + 'd', data[4:12])
    if not math.isfinite(value):
        raise ValueError(f'non-finite value {value}')
    return value


def sdk_parameter(name, value):
    """A :class:`foxglove.Parameter` of a Python value (float types kept as float64)."""
    if hasattr(value, 'tolist'):            # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, tuple):
        value = list(value)
    if isinstance(value, float):
        return foxglove.Parameter(name, value=value, type=foxglove.ParameterType.Float64)
    if (isinstance(value, list) and value and any(isinstance(v, float) for v in value)
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        return foxglove.Parameter(name, value=[float(v) for v in value],
                                  type=foxglove.ParameterType.Float64Array)
    if isinstance(value, (bool, int, str, bytes, list, dict)):
        return foxglove.Parameter(name, value=value)
    raise ValueError(f'parameter {name!r}: unsupported type {type(value).__name__}')


def own_tcp_sockets(port, state):
    """This process's TCP sockets on local ``port`` in ``state`` (/proc/net/tcp's ``st``:
    '01' established, '0A' listening); None where there is no /proc."""
    inodes = set()
    try:
        fds = os.listdir('/proc/self/fd')
    except OSError:
        return None
    for fd in fds:
        try:
            link = os.readlink(f'/proc/self/fd/{fd}')
        except OSError:
            continue
        if link.startswith('socket:['):
            inodes.add(link[8:-1])
    count = 0
    for table in ('/proc/self/net/tcp', '/proc/self/net/tcp6'):
        try:
            with open(table) as f:
                rows = f.read().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            fields = row.split()    # sl local_address rem_address st ... inode (10th column)
            if (len(fields) > 9 and fields[3] == state and fields[9] in inodes
                    and int(fields[1].rpartition(':')[2], 16) == port):
                count += 1
    return count


class FoxgloveView:
    """A Foxglove WebSocket server for the simulator's topics (see the module docstring).

    Args:
        port: TCP port; 0 picks a free one (:attr:`port` tells which).
        channels: ``(topic, msgtype, schema_text)`` of each served topic: message encoding
            ``cdr``, schema encoding ``ros2msg``, schema name ``msgtype``.
        on_command: ``on_command(topic, value)``, called from the server's thread with the
            value of a client-published std_msgs/msg/Float64 on a command topic.
        host: address to bind.
        name: server name shown by the app.
        parameters: ``{name: value}`` served read-only (Parameters capability).
        command_topics: topics on which clients may publish std_msgs/msg/Float64 (cdr).
        latched: served topics whose last payload a new subscriber receives.
        on_warning: ``on_warning(text)`` for dropped client messages and refused parameter
            sets (default: this module's logger); never raises into the server.
        clock: advertise the Time capability and broadcast the published log times.
        message_backlog_size: outgoing messages buffered per client (SDK default 1024).

    Raises:
        ValueError: the port is out of range or cannot be bound, or a channel is repeated.
    """

    def __init__(self, port, channels, on_command=None, host='127.0.0.1', name='bicycle_sim',
                 parameters=None, *, command_topics=(), latched=(), on_warning=None,
                 clock=True, message_backlog_size=None):
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise ValueError(f'Foxglove WebSocket port {port!r} is not a TCP port (0..65535)')
        self.command_topics = frozenset(command_topics)
        self._on_command = on_command
        self._on_warning = on_warning or _LOG.warning
        self._time = bool(clock)
        # _lock guards the view's state and is never held across an SDK call; _latch_lock
        # orders the latched payloads with their logging (the SDK calls on_subscribe with no
        # lock of its own held).
        self._lock = threading.Lock()
        self._latch_lock = threading.Lock()
        self._latched = {topic: None for topic in latched}    # topic -> (payload, log time)
        self._last_time = None
        self._client_channels = {}      # (client id, client channel id) -> ClientChannel
        self._subscriptions = {}        # client id -> {channel id}
        self._warned = {}               # warning key -> count
        self._parameters = {}
        self._context = foxglove.Context()
        self._channels = {}
        self._server = None
        try:
            self._make_channels(channels)
            unknown = set(self._latched) - set(self._channels)
            if unknown:
                raise ValueError(f'latched topics not served: {", ".join(sorted(unknown))}')
            self._parameters = {key: sdk_parameter(key, value)
                                for key, value in (parameters or {}).items()
                                if value is not None}
            self._channel_topics = {channel.id(): topic
                                    for topic, channel in self._channels.items()}
            self._server = self._start(host, port, name, message_backlog_size)
        except BaseException:
            for channel in self._channels.values():
                channel.close()
            raise
        self.port = self._server.port
        self.host = host

    def _make_channels(self, channels):
        for topic, msgtype, schema_text in channels:
            if topic in self._channels:
                raise ValueError(f'topic {topic!r} given twice')
            data = schema_text.encode() if isinstance(schema_text, str) else bytes(schema_text)
            schema = foxglove.Schema(name=msgtype, encoding=SCHEMA_ENCODING, data=data)
            self._channels[topic] = foxglove.Channel(
                topic, schema=schema, message_encoding=MESSAGE_ENCODING, context=self._context)

    def _start(self, host, port, name, message_backlog_size):
        capabilities = [Capability.Parameters]
        if self.command_topics:
            capabilities.append(Capability.ClientPublish)
        if self._time:
            capabilities.append(Capability.Time)
        try:
            return foxglove.start_server(
                name=name, host=host, port=port, capabilities=capabilities,
                server_listener=_Listener(self),
                supported_encodings=[MESSAGE_ENCODING] if self.command_topics else None,
                context=self._context, message_backlog_size=message_backlog_size)
        except Exception as err:     # the SDK raises RuntimeError('FoxgloveError: ...')
            reason = ' '.join(str(err).split())
            raise ValueError(f'cannot serve Foxglove WebSocket on {host}:{port}: '
                             f'{reason}') from None

    # -- the node's side -------------------------------------------------------------------

    def publish(self, topic, data, log_time_ns):
        """Send CDR ``data`` on a served topic to its subscribers (a no-op once closed)."""
        channel = self._channels.get(topic)
        if channel is None:
            raise KeyError(f'not a topic of this Foxglove view: {topic!r}')
        data, log_time_ns = bytes(data), int(log_time_ns)
        server = self._server
        if server is None:
            return
        if topic in self._latched:
            with self._latch_lock:      # a concurrent subscriber's copy is never the older one
                self._latched[topic] = (data, log_time_ns)
                channel.log(data, log_time=log_time_ns)
        else:
            channel.log(data, log_time=log_time_ns)
        if self._time:
            with self._lock:
                advanced = self._last_time is None or log_time_ns > self._last_time
                if advanced:
                    self._last_time = log_time_ns
            if advanced:
                server.broadcast_time(log_time_ns)

    def broadcast_time(self, time_ns):
        """Broadcast ``time_ns`` as the server time (Time capability; a no-op when closed)."""
        server = self._server
        if server is not None and self._time:
            with self._lock:
                self._last_time = int(time_ns)
            server.broadcast_time(int(time_ns))

    def subscribed(self, topic):
        """True when at least one client is subscribed to a served topic."""
        return self._channels[topic].has_sinks()

    def set_parameters(self, values):
        """Change served parameter values and send them to the clients subscribed to them."""
        updated = [sdk_parameter(key, value) for key, value in values.items()
                   if value is not None]
        with self._lock:
            self._parameters.update((p.name, p) for p in updated)
        server = self._server
        if server is not None and updated:
            server.publish_parameter_values(updated)

    def clients(self):
        """The number of connected clients (established WebSocket connections to the port).

        From this process's sockets in /proc; where there is no /proc, the clients that hold a
        subscription.
        """
        with self._lock:
            if self._server is None:
                return 0
            subscribed = sum(1 for channels in self._subscriptions.values() if channels)
        count = own_tcp_sockets(self.port, ESTABLISHED)
        return subscribed if count is None else count

    def close(self):
        """Stop the server and free the port (idempotent).

        Returns once the listening socket is closed (the SDK's ``stop`` returns before it is),
        so the port can be bound again at once.  Not to be called from ``on_command`` or
        ``on_warning`` (the server's thread): stopping waits for that thread.
        """
        with self._lock:
            server, self._server = self._server, None
        if server is None:
            return
        server.stop()
        for channel in self._channels.values():
            channel.close()
        deadline = time.monotonic() + CLOSE_TIMEOUT
        while own_tcp_sockets(self.port, LISTENING) and time.monotonic() < deadline:
            time.sleep(0.001)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- the server's side (called from the SDK's threads through _Listener) -----------------

    def _warn(self, key, text, throttle=True):
        """One line to on_warning and as a status to the clients: on the 1st, 10th, 100th ...
        occurrence of ``key`` (every time without ``throttle``)."""
        text = ' '.join(str(text).splitlines())
        with self._lock:
            count = self._warned[key] = self._warned.get(key, 0) + 1
            server = self._server
        if throttle and count != 10 ** (len(str(count)) - 1):
            return
        if throttle and count > 1:
            text = f'{text} ({count} times)'
        try:
            self._on_warning(text)
        except Exception:
            _LOG.exception('on_warning raised')
        if server is not None:
            server.publish_status(text, foxglove.StatusLevel.Warning)

    def _subscribed(self, client_id, channel_id, on):
        topic = self._channel_topics.get(channel_id)
        with self._lock:
            channels = self._subscriptions.setdefault(client_id, set())
            (channels.add if on else channels.discard)(channel_id)
            if not channels:
                del self._subscriptions[client_id]
        if not on or topic not in self._latched:
            return
        with self._latch_lock:
            if self._latched[topic] is not None and self._server is not None:
                data, log_time = self._latched[topic]
                # The client is subscribed by now, so this reaches it (and, the SDK having no
                # per-client log in Python, every other subscriber of the channel again).
                self._channels[topic].log(data, log_time=log_time)

    def _advertised(self, client_id, channel):
        with self._lock:
            self._client_channels[client_id, channel.id] = channel

    def _unadvertised(self, client_id, channel_id):
        with self._lock:
            self._client_channels.pop((client_id, channel_id), None)

    def _message(self, client_id, channel_id, data):
        with self._lock:
            channel = self._client_channels.get((client_id, channel_id))
        where = f'client {client_id} channel {channel_id}'
        if channel is None:
            self._warn((client_id, channel_id, 'unknown'),
                       f'Foxglove: dropped a message on unadvertised {where}')
            return
        where = f'{channel.topic!r} ({channel.schema_name}, {channel.encoding}) from {where}'
        if channel.topic not in self.command_topics:
            kind, reason = 'topic', ('not a command topic ('
                                     + ', '.join(sorted(self.command_topics)) + ')')
        elif channel.schema_name != COMMAND_SCHEMA:
            kind, reason = 'schema', f'the schema is not {COMMAND_SCHEMA}'
        elif channel.encoding != MESSAGE_ENCODING:
            kind, reason = 'encoding', f'the encoding is not {MESSAGE_ENCODING}'
        else:
            try:
                value = decode_float64(data)
            except ValueError as err:
                kind, reason = 'payload ' + str(err).split()[0], str(err)
            else:
                self._command(channel.topic, value)
                return
        self._warn((client_id, channel_id, kind),
                   f'Foxglove: dropped a message on {where}: {reason}')

    def _command(self, topic, value):
        if self._on_command is None:
            return
        try:
            self._on_command(topic, value)
        except Exception as err:
            self._warn(('on_command', topic, type(err).__name__),
                       f'Foxglove: on_command({topic!r}, {value!r}) raised '
                       f'{type(err).__name__}: {err}')

    def _get_parameters(self, names):
        with self._lock:
            if not names:
                return list(self._parameters.values())
            return [self._parameters[n] for n in names if n in self._parameters]

    def _set_parameters(self, parameters):
        names = [p.name for p in parameters]
        self._warn('set_parameters', 'Foxglove: parameters are read-only, refused setting '
                   + ', '.join(names), throttle=False)
        return self._get_parameters(names) if names else []


class _Listener(ServerListener):
    """The SDK's callbacks, forwarded to the view; nothing raises into the SDK's thread."""

    def __init__(self, view):
        self._view = view

    def _guard(self, method, *args, default=None):
        try:
            return method(*args)
        except Exception:
            _LOG.exception('Foxglove view callback %s failed', method.__name__)
            return default

    def on_subscribe(self, client, channel):
        self._guard(self._view._subscribed, client.id, channel.id, True)

    def on_unsubscribe(self, client, channel):
        self._guard(self._view._subscribed, client.id, channel.id, False)

    def on_client_advertise(self, client, channel):
        self._guard(self._view._advertised, client.id, channel)

    def on_client_unadvertise(self, client, client_channel_id):
        self._guard(self._view._unadvertised, client.id, client_channel_id)

    def on_message_data(self, client, client_channel_id, data):
        self._guard(self._view._message, client.id, client_channel_id, data)

    def on_get_parameters(self, client, param_names, request_id=None):
        return self._guard(self._view._get_parameters, param_names, default=[])

    def on_set_parameters(self, client, parameters, request_id=None):
        return self._guard(self._view._set_parameters, parameters, default=[])
