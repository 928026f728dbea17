"""CDR templates: the serialised bytes of a message whose layout is fixed, refilled by
``struct`` without building or serialising a message object.

A state message of the node has the same names, frame ids and array lengths at every
publication; only numbers change (stamps, positions, poses, twists).  :func:`encode` serialises
a message as rmw_fastrtps does (CDR, little endian, XCDR1 alignment: a primitive of n bytes at
a multiple of n after the 4-byte encapsulation header, at most 8) and reports the byte offset
of every primitive field; :class:`CdrTemplate` keeps a prototype's bytes and packs new values
of chosen fields into a copy with one ``struct`` call.  Padding bytes are zero (rclpy leaves
them as they were in memory), so the bytes equal rclpy's wherever rclpy's are not padding;
deserialised they give the same message.
"""

import struct
from typing import NamedTuple

from rclpy.serialization import deserialize_message, serialize_message
from rosidl_parser.definition import (AbstractSequence, AbstractString, AbstractWString,
                                      Array, BasicType, NamespacedType)

_CODES = {'double': 'd', 'float': 'f', 'int64': 'q', 'uint64': 'Q', 'int32': 'i',
          'uint32': 'I', 'int16': 'h', 'uint16': 'H', 'int8': 'b', 'uint8': 'B',
          'boolean': '?', 'octet': 'c'}
_HEADER = b'\x00\x01\x00\x00'   # CDR, little endian


class Encoded(NamedTuple):
    """A message's CDR bytes, its primitive fields and its padding."""

    data: bytes
    #: {field path: (offset, struct code)} of every primitive, e.g. 'pose.position.x',
    #: 'position[2]', 'markers[3].header.stamp.sec'.
    fields: dict
    #: The offsets of the alignment padding (zero here; whatever was in memory in rclpy's).
    padding: tuple


class _Encoder:
    def __init__(self):
        self.data = bytearray(_HEADER)
        self.fields = {}
        self.padding = []

    def align(self, size):
        pad = -(len(self.data) - len(_HEADER)) % min(size, 8)
        self.padding += range(len(self.data), len(self.data) + pad)
        self.data += bytes(pad)

    def primitive(self, code, value, path):
        size = struct.calcsize(code)
        self.align(size)
        self.fields[path] = (len(self.data), code)
        self.data += struct.pack('<' + code, value)

    def string(self, value):
        raw = value.encode() + b'\x00'
        self.primitive('I', len(raw), None)
        self.data += raw

    def value(self, kind, value, path):
        if isinstance(kind, BasicType):
            if kind.typename not in _CODES:
                raise ValueError(f'{path}: CDR templates do not support {kind.typename}')
            self.primitive(_CODES[kind.typename], value, path)
        elif isinstance(kind, AbstractWString):
            raise ValueError(f'{path}: CDR templates do not support wide strings')
        elif isinstance(kind, AbstractString):
            self.string(value)
        elif isinstance(kind, NamespacedType):
            self.message(value, path + '.')
        elif isinstance(kind, (AbstractSequence, Array)):
            if isinstance(kind, AbstractSequence):
                self.primitive('I', len(value), None)
            for index, item in enumerate(value):
                self.value(kind.value_type, item, f'{path}[{index}]')
        else:
            raise ValueError(f'{path}: unknown field type {kind!r}')

    def message(self, msg, prefix=''):
        for name, kind in zip(msg.get_fields_and_field_types(), type(msg).SLOT_TYPES):
            self.value(kind, getattr(msg, name), prefix + name)


def encode(msg):
    """The :class:`Encoded` CDR bytes of a ROS message."""
    encoder = _Encoder()
    encoder.message(msg)
    encoder.fields.pop(None, None)
    return Encoded(bytes(encoder.data), encoder.fields, tuple(encoder.padding))


class CdrTemplate:
    """The CDR bytes of ``msg`` with the fields ``slots`` replaced at each :attr:`pack`.

    ``slots`` is a list of (field path, group, index): :attr:`pack` ``(*groups)`` returns the
    message's bytes with ``groups[group][index]`` in each slot's field, e.g. every header
    stamp of a message from the one (sec, nanosec) group.  The slots must be in the order of
    the fields in the message.  Raises ValueError when a path is not a primitive field of the
    message, or when the template does not deserialise as rclpy's serialisation of ``msg``
    does (float32 fields are rounded in both).
    """

    def __init__(self, msg, slots):
        data, fields, _ = encode(msg)
        kind = type(msg)
        if deserialize_message(data, kind) != deserialize_message(serialize_message(msg), kind):
            raise ValueError(f'the CDR template of {kind.__name__} does not deserialise as '
                             "rclpy's bytes do")
        fmt, args, runs, end = ['<'], [], [], len(_HEADER)
        args.append(data[:end])
        fmt.append(f'{end}s')
        for path, group, index in slots:
            if path not in fields:
                raise ValueError(f'{type(msg).__name__} has no primitive field {path}')
            offset, code = fields[path]
            if offset < end:
                raise ValueError(f'slot {path} is out of order')
            contiguous = (offset == end and runs and runs[-1][2] == group
                          and runs[-1][4] == index)
            if offset > end:
                fmt.append(f'{offset - end}s')
                args.append(data[end:offset])
            if contiguous:
                runs[-1][1] += 1
                runs[-1][4] += 1
            else:
                runs.append([len(args), len(args) + 1, group, index, index + 1])
            fmt.append(code)
            args.append(struct.unpack_from('<' + code, data, offset)[0])
            end = offset + struct.calcsize(code)
        if end < len(data):
            fmt.append(f'{len(data) - end}s')
            args.append(data[end:])
        self.size = len(data)
        self._struct = struct.Struct(''.join(fmt))
        self.pack = _packer(self._struct.pack, args, runs)


def _packer(pack, args, runs):
    """``pack(*groups)``: ``pack`` (a ``Struct.pack``) of ``args``, whose runs
    ``[start, stop, group, first, last]`` are ``groups[group][first:last]`` and the rest
    constants, as one call whose argument list is spelled out (generated source: a third
    faster than filling a list of arguments)."""
    names, parts, runs = {'_pack': pack}, [], {run[0]: run for run in runs}
    groups = 1 + max((run[2] for run in runs.values()), default=0)
    position = 0
    while position < len(args):
        if position in runs:
            start, stop, group, first, last = runs[position]
            parts += [f'g{group}[{i}]' for i in range(first, last)]
            position = stop
        else:
            names[f'c{position}'] = args[position]
            parts.append(f'c{position}')
            position += 1
    params = ', '.join(f'g{group}' for group in range(groups))
    source = f'def pack({params}):\n    return _pack({", ".join(parts)})\n'
    exec(compile(source, '<cdr template>', 'exec'), names)   # noqa: S102 (our own source)
    return names['pack']
