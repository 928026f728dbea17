"""The MCAP schemas are rosbag2's message definition texts, byte for byte (ROS-free).

The reference below is an independent transcription of rosbag2's algorithm (Jazzy):
``LocalMessageDefinitionSource`` in ``rosbag2_cpp/src/rosbag2_cpp/message_definitions/
local_message_definition_source.cpp`` of ros2/rosbag2, written from the C++ source on bytes
(the project's :func:`bicycle_sim.recording.message_definition` is not used by it):

* ``load_message_spec``: the type must match ``PACKAGE_TYPENAME_REGEX`` (``pkg/Type`` or
  ``pkg/msg/Type``); its file is ``<share dir of pkg>/msg/<Type>.msg`` read whole; its
  dependencies are the ``std::set`` (sorted, unique) of the ``MSG_FIELD_TYPE_REGEX`` captures
  that are not in ``PRIMITIVE_TYPES``, with ``<pkg>/`` put before the names without a ``/``;
* ``get_full_text``: ``append_recursive(root)`` is the file's text, then for each dependency
  not seen yet (the root is not marked seen) ``"\\n" + delimiter(dep) + append_recursive(dep)``;
  ``delimiter`` is 80 ``=``, ``\\n``, ``MSG: ``, the dependency as spelled, ``\\n``;
* the share directory is ament_index's: the first prefix with
  ``share/ament_index/resource_index/packages/<pkg>`` (here sys.prefix, then
  AMENT_PREFIX_PATH, the prefixes the project reads; a prefix with ``share/<pkg>`` but no
  marker is taken only when no prefix has the marker).
"""

import os
from pathlib import Path
import re
import sys

import pytest

from bicycle_sim import recording
from bicycle_sim.interface import topics

# ------------------------------------------------------------------------------------------
# rosbag2's algorithm (local_message_definition_source.cpp), on bytes

MSG_FIELD_TYPE_REGEX = re.compile(rb'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
PACKAGE_TYPENAME_REGEX = re.compile(r'^([a-zA-Z0-9_]+)/(?:msg/)?([a-zA-Z0-9_]+)$', re.ASCII)
ROSBAG2_PRIMITIVE_TYPES = {
    b'bool', b'byte', b'char', b'float32', b'float64', b'int8', b'uint8',
    b'int16', b'uint16', b'int32', b'uint32', b'int64', b'uint64', b'string'}
MAX_RECURSION_DEPTH = 50   # ROSBAG2_CPP_LOCAL_MESSAGE_DEFINITION_SOURCE_MAX_RECURSION_DEPTH
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'


class DefinitionNotFoundError(Exception):
    pass


def prefixes():
    env = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    return [Path(sys.prefix)] + [Path(p) for p in env]


def get_package_share_directory(package):
    for prefix in prefixes():
        if (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / package).is_file():
            return prefix / 'share' / package
    for prefix in prefixes():
        if (prefix / 'share' / package).is_dir():
            return prefix / 'share' / package
    raise DefinitionNotFoundError(package)


def parse_msg_dependencies(text, package_context):
    dependencies = set()
    for match in MSG_FIELD_TYPE_REGEX.finditer(text):
        type_ = match.group(1)
        if type_ in ROSBAG2_PRIMITIVE_TYPES:
            continue
        dependencies.add(type_ if b'/' in type_ else package_context + b'/' + type_)
    return sorted(dependencies)   # std::set<std::string>: byte order


class LocalMessageDefinitionSource:
    def __init__(self):
        self.msg_specs = {}   # topic type (bytes, as spelled) -> (dependencies, text)

    @staticmethod
    def delimiter(topic_type):
        return b'=' * 80 + b'\n' + b'MSG: ' + topic_type + b'\n'

    def load_message_spec(self, topic_type):
        if topic_type in self.msg_specs:
            return self.msg_specs[topic_type]
        match = PACKAGE_TYPENAME_REGEX.fullmatch(topic_type.decode())   # std::regex_match
        assert match, f'type name not understood: {topic_type}'
        package = match.group(1)
        path = get_package_share_directory(package) / 'msg' / f'{match.group(2)}.msg'
        try:
            contents = path.read_bytes()
        except OSError:
            raise DefinitionNotFoundError(topic_type) from None
        spec = (parse_msg_dependencies(contents, package.encode()), contents)
        self.msg_specs[topic_type] = spec
        return spec

    def get_full_text(self, root_topic_type):
        seen_deps = set()

        def append_recursive(topic_type, depth):
            assert depth > 0, f'max recursion depth resolving {root_topic_type}'
            dependencies, text = self.load_message_spec(topic_type)
            result = text
            for dep in dependencies:
                if dep not in seen_deps:
                    seen_deps.add(dep)
                    result += b'\n' + self.delimiter(dep) + append_recursive(dep, depth - 1)
            return result
        return append_recursive(root_topic_type.encode(), MAX_RECURSION_DEPTH)


def rosbag2_text(msgtype):
    return LocalMessageDefinitionSource().get_full_text(msgtype)


# ------------------------------------------------------------------------------------------
# the project's schemas

def recorded_types():
    return sorted({spec.type for spec in topics.TOPICS} | {TF_MESSAGE})


def first_difference(a, b):
    """Where two byte strings first differ, in words ('' if equal)."""
    if a == b:
        return ''
    i = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    return f'differ at byte {i}: {a[max(0, i - 40):i + 40]!r} vs {b[max(0, i - 40):i + 40]!r}'


def reference_or_skip(msgtype):
    try:
        return rosbag2_text(msgtype)
    except DefinitionNotFoundError as exc:
        if msgtype == TF_MESSAGE:
            pytest.skip(f'{TF_MESSAGE} is not installed (no share/tf2_msgs/msg/TFMessage.msg)')
        raise AssertionError(f'no .msg file for {exc} ({msgtype}), which the project records')


@pytest.mark.parametrize('msgtype', recorded_types())
def test_schema_is_rosbag2s_text_byte_for_byte(msgtype):
    expected = reference_or_skip(msgtype)
    got = recording.message_definition(msgtype).encode()
    assert got == expected, first_difference(got, expected)


def test_reference_names_dependencies_as_the_fields_do():
    text = rosbag2_text('nav_msgs/msg/Odometry')
    odometry = (get_package_share_directory('nav_msgs') / 'msg' / 'Odometry.msg').read_bytes()
    assert text.startswith(odometry + b'\n' + b'=' * 80 + b'\nMSG: geometry_msgs/')
    names = re.findall(rb'^MSG: (.*)$', text, flags=re.M)
    assert names == [b'geometry_msgs/PoseWithCovariance', b'geometry_msgs/Pose',
                     b'geometry_msgs/Point', b'geometry_msgs/Quaternion',
                     b'geometry_msgs/TwistWithCovariance', b'geometry_msgs/Twist',
                     b'geometry_msgs/Vector3', b'std_msgs/Header', b'builtin_interfaces/Time']
    assert text.endswith((get_package_share_directory('builtin_interfaces') / 'msg'
                          / 'Time.msg').read_bytes())


def test_the_comparison_fails_for_the_old_layout():
    expected = rosbag2_text('geometry_msgs/msg/PoseStamped')
    got = recording.message_definition('geometry_msgs/msg/PoseStamped').encode()
    assert got == expected
    # The layout before: full 'pkg/msg/Type' names, no blank line before a separator.
    old_names = got.replace(b'MSG: std_msgs/Header', b'MSG: std_msgs/msg/Header')
    old_join = re.sub(rb'\n+(?==)', b'\n', got)
    for old in (old_names, old_join):
        assert old != expected and first_difference(old, expected)


def _write_msg(prefix, package, name, text, marker=True):
    path = prefix / 'share' / package / 'msg' / f'{name}.msg'
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(text)
    if marker:
        index = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
        index.mkdir(parents=True, exist_ok=True)
        (index / package).write_bytes(b'')


ROOT_MSG = (b'# A root type: Comment words are not types\r\n'
            b'demo_msgs/msg/Leaf leaf_a   # spelled with msg/\r\n'
            b'Leaf leaf_b\n'
            b'  Leaf[3] fixed\n'
            b'Leaf[<=2] bounded\n'
            b'std_msgs/Header header\n'
            b'int32 LIMIT=3\n'
            b'string<=5 short_name\n'
            b'Twig twig')          # no final newline
LEAF_MSG = b'float64 x\n'
TWIG_MSG = b'Leaf leaf\nstring name\n\n'


def test_same_package_names_msg_spellings_and_exact_bytes(tmp_path, monkeypatch):
    prefix = tmp_path / 'prefix'
    _write_msg(prefix, 'demo_msgs', 'Root', ROOT_MSG)
    _write_msg(prefix, 'demo_msgs', 'Leaf', LEAF_MSG)
    _write_msg(prefix, 'demo_msgs', 'Twig', TWIG_MSG)
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    share = get_package_share_directory('std_msgs').parent
    header = (share / 'std_msgs' / 'msg' / 'Header.msg').read_bytes()
    time = (share / 'builtin_interfaces' / 'msg' / 'Time.msg').read_bytes()
    sep = b'\n' + b'=' * 80 + b'\nMSG: '
    # Sorted: demo_msgs/Leaf < demo_msgs/Twig < demo_msgs/msg/Leaf < std_msgs/Header; the two
    # spellings of Leaf are two entries (as in rosbag2); Twig's Leaf was seen already.
    expected = (ROOT_MSG + sep + b'demo_msgs/Leaf\n' + LEAF_MSG
                + sep + b'demo_msgs/Twig\n' + TWIG_MSG
                + sep + b'demo_msgs/msg/Leaf\n' + LEAF_MSG
                + sep + b'std_msgs/Header\n' + header
                + sep + b'builtin_interfaces/Time\n' + time)
    assert rosbag2_text('demo_msgs/msg/Root') == expected
    got = recording.message_definition('demo_msgs/msg/Root').encode()
    assert got == expected, first_difference(got, expected)
    assert recording.message_definition('demo_msgs/Root') == got.decode()


def _schemas_in_file(path):
    """Every Schema record of the file (data section and summary) and the channels' types."""
    from mcap.reader import make_reader
    from mcap.records import Channel, Schema
    from mcap.stream_reader import StreamReader
    with open(path, 'rb') as f:
        records = list(StreamReader(f, validate_crcs=True).records)
    with open(path, 'rb') as f:
        summary = make_reader(f).get_summary()
    schemas = [r for r in records if isinstance(r, Schema)] + list(summary.schemas.values())
    by_id = {s.id: s.name for s in schemas}
    channels = {r.topic: by_id[r.schema_id] for r in records if isinstance(r, Channel)}
    return schemas, channels


def test_a_recordings_schemas_are_exactly_rosbag2s_texts(tmp_path):
    from bicycle_sim.interface import settings
    from bicycle_sim.ros.headless import simulate_to_mcap
    path = tmp_path / 'run.mcap'
    simulate_to_mcap(path, 0.2, progress=False)
    schemas, channels = _schemas_in_file(path)
    # every recorded topic has its channel and its type's schema
    expected = {spec.name.lstrip('/'): spec.type
                for spec in topics.recorded(settings.defaults(), headless=True)}
    assert {topic.lstrip('/'): msgtype for topic, msgtype in channels.items()} == expected
    assert {s.name for s in schemas} == set(expected.values())
    for schema in schemas:
        assert schema.encoding == 'ros2msg', schema.name
        text = rosbag2_text(schema.name)
        assert schema.data == text, f'{schema.name}: {first_difference(schema.data, text)}'
