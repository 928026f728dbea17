"""ROS 2 message definitions for MCAP schemas, from the installed interface files (ROS-free).

An MCAP ``ros2msg`` schema holds the complete message definition as rosbag2 writes it: the
type's ``.msg`` text, then for every nested type a line of 80 ``=`` (:data:`DEFINITION_SEPARATOR`)
and ``MSG: pkg/msg/Type`` and its text (:func:`message_definition`).  The channels carry the
type's RIHS01 hash (:func:`type_hash`).  Both come from the ``.msg`` and ``.json`` files under
``share/<pkg>/msg`` of the prefixes :func:`interface_share_dirs` lists.
"""

import json
import os
import pathlib
import re
import sys

from bicycle_sim.errors import RecordingError

PRIMITIVE_TYPES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'))
DEFINITION_SEPARATOR = '=' * 80


def interface_share_dirs():
    """Directories that may hold ``<pkg>/msg/<Type>.msg``: sys.prefix/share, AMENT_PREFIX_PATH."""
    dirs = [pathlib.Path(sys.prefix) / 'share']
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            dirs.append(pathlib.Path(prefix) / 'share')
    return dirs


def _interface_file(msgtype, suffix):
    pkg, kind, name = _split_type(msgtype)
    tried = []
    for share in interface_share_dirs():
        path = share / pkg / kind / f'{name}{suffix}'
        if path.is_file():
            return path
        tried.append(str(path))
    raise RecordingError(f'no {suffix} file for {msgtype}; looked in: {", ".join(tried)}')


def _split_type(msgtype):
    parts = msgtype.split('/')
    if len(parts) == 2:
        return parts[0], 'msg', parts[1]
    if len(parts) == 3:
        return tuple(parts)
    raise RecordingError(f'not a ROS message type name: {msgtype!r} (expected pkg/msg/Type)')


def _field_types(text, package):
    """Full names of the non-primitive field types used in a .msg text."""
    found = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        type_token = line.split()[0]
        if re.match(r'\w+\s*=', line[len(type_token):].strip()):
            continue   # a constant: TYPE NAME=VALUE
        base = type_token.split('[', 1)[0].split('<=', 1)[0]
        if base in PRIMITIVE_TYPES:
            continue
        if '/' not in base:
            base = f'{package}/{base}'
        pkg, _, name = _split_type(base)
        found.append(f'{pkg}/msg/{name}')
    return found


def message_definition(msgtype):
    """The complete ``ros2msg`` definition of msgtype (rosbag2's layout), from .msg files."""
    pkg, kind, name = _split_type(msgtype)
    root = f'{pkg}/{kind}/{name}'
    text = _interface_file(root, '.msg').read_text()
    parts = [text.rstrip('\n')]
    seen = {root}
    pending = _field_types(text, pkg)
    while pending:
        dep = pending.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        dep_text = _interface_file(dep, '.msg').read_text()
        parts += [DEFINITION_SEPARATOR, f'MSG: {dep}', dep_text.rstrip('\n')]
        pending += _field_types(dep_text, dep.split('/')[0])
    return '\n'.join(parts) + '\n'


def type_hash(msgtype):
    """The RIHS01 type description hash of msgtype from its .json file, or '' if unknown."""
    try:
        data = json.loads(_interface_file(msgtype, '.json').read_text())
    except (RecordingError, ValueError):
        return ''
    pkg, kind, name = _split_type(msgtype)
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == f'{pkg}/{kind}/{name}':
            return entry.get('hash_string', '')
    return ''
