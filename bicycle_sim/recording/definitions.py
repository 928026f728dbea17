"""ROS 2 message definitions for MCAP schemas, from the installed interface files (ROS-free).

An MCAP ``ros2msg`` schema holds the complete message definition exactly as rosbag2 (Jazzy)
writes it (``LocalMessageDefinitionSource::get_full_text`` in rosbag2_cpp's
``local_message_definition_source.cpp``), :func:`message_definition`:

* the root type's ``.msg`` file, byte for byte (comments, blank lines, trailing newline);
* then, depth first, every nested type once: for each type its dependencies in sorted order,
  each followed at once by its own dependencies.  A dependency is appended as a newline, a line
  of 80 ``=`` (:data:`DEFINITION_SEPARATOR`), the line ``MSG: <name>`` and that type's
  ``.msg`` file, byte for byte;
* ``<name>`` is the type exactly as the field spells it (``std_msgs/Header``, or
  ``pkg/msg/Type`` if the field says so); a field type without a package gets the referring
  type's package (``MeshFile`` in visualization_msgs/Marker is ``visualization_msgs/MeshFile``).
  A name is looked up as ``share/<pkg>/msg/<Type>.msg`` with or without ``msg/``, but types
  are told apart by that spelling, so the two spellings of one type would both be appended.

The field types are what rosbag2's ``MSG_FIELD_TYPE_REGEX`` (:data:`FIELD_TYPE_PATTERN`)
finds: the first word of a line, with an array suffix, followed by whitespace; its
:data:`PRIMITIVE_TYPES` (rosbag2's list, which has no ``wstring``) are not types to append.
Foxglove's ``@foxglove/rosmsg`` (ros2 mode) and ``mcap_ros2`` parse this layout.

The channels carry the type's RIHS01 hash (:func:`type_hash`).  Both come from the ``.msg``
and ``.json`` files under ``share/<pkg>/msg`` of the prefixes :func:`interface_share_dirs`
lists (rosbag2 asks the ament index; these are the same files).
"""

import json
import os
import pathlib
import re
import sys

from bicycle_sim.errors import RecordingError

#: rosbag2's PRIMITIVE_TYPES: field types that are not messages (no ``wstring``, as there).
PRIMITIVE_TYPES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string'))
DEFINITION_SEPARATOR = '=' * 80
#: rosbag2's MSG_FIELD_TYPE_REGEX (ECMAScript; ``^`` is the start of the text only).
FIELD_TYPE_PATTERN = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+', re.ASCII)
#: rosbag2's PACKAGE_TYPENAME_REGEX: ``pkg/Type`` or ``pkg/msg/Type``.
TYPE_NAME_PATTERN = re.compile(r'([a-zA-Z0-9_]+)/(?:msg/)?([a-zA-Z0-9_]+)', re.ASCII)
#: rosbag2's ROSBAG2_CPP_LOCAL_MESSAGE_DEFINITION_SOURCE_MAX_RECURSION_DEPTH.
MAX_DEPTH = 50


def interface_share_dirs():
    """Directories that may hold ``<pkg>/msg/<Type>.msg``: sys.prefix/share, AMENT_PREFIX_PATH."""
    dirs = [pathlib.Path(sys.prefix) / 'share']
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            dirs.append(pathlib.Path(prefix) / 'share')
    return dirs


def _interface_file(msgtype, suffix):
    pkg, name = _split_type(msgtype)
    tried = []
    for share in interface_share_dirs():
        path = share / pkg / 'msg' / f'{name}{suffix}'
        if path.is_file():
            return path
        tried.append(str(path))
    raise RecordingError(f'no {suffix} file for {msgtype}; looked in: {", ".join(tried)}')


def _split_type(msgtype):
    """(package, type name) of ``pkg/Type`` or ``pkg/msg/Type``."""
    match = TYPE_NAME_PATTERN.fullmatch(msgtype)
    if match is None:
        raise RecordingError(f'not a ROS message type name: {msgtype!r} (expected pkg/msg/Type)')
    return match.group(1), match.group(2)


def _msg_text(msgtype):
    """The .msg file of msgtype, exactly (no newline translation)."""
    return _interface_file(msgtype, '.msg').read_bytes().decode('utf-8')


def _dependencies(text, package):
    """rosbag2's parse_msg_dependencies: the sorted set of the non-primitive field types."""
    found = set()
    for match in FIELD_TYPE_PATTERN.finditer(text):
        name = match.group(1)
        if name in PRIMITIVE_TYPES:
            continue
        found.add(name if '/' in name else f'{package}/{name}')
    return sorted(found)


def message_definition(msgtype):
    """The complete ``ros2msg`` definition of msgtype, byte for byte as rosbag2 writes it."""
    seen = set()

    def append(name, depth):
        if depth <= 0:
            raise RecordingError(f'reached the maximum depth resolving the definition of '
                                 f'{msgtype}')
        text = _msg_text(name)
        parts = [text]
        for dep in _dependencies(text, _split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                parts += ['\n', DEFINITION_SEPARATOR, '\nMSG: ', dep, '\n', append(dep, depth - 1)]
        return ''.join(parts)
    return append(msgtype, MAX_DEPTH)


def type_hash(msgtype):
    """The RIHS01 type description hash of msgtype from its .json file, or '' if unknown."""
    try:
        data = json.loads(_interface_file(msgtype, '.json').read_text())
    except (RecordingError, ValueError):
        return ''
    pkg, name = _split_type(msgtype)
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == f'{pkg}/msg/{name}':
            return entry.get('hash_string', '')
    return ''
