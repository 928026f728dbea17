"""Safe reading of YAML parameter files: bounded size, no anchors or aliases, shallow nesting.

A parameter file is a small mapping with one flat ``parameters`` mapping, so anything else a
YAML file can express is refused before it is expanded: files larger than
:data:`MAX_FILE_BYTES`, anchors and aliases (a "billion laughs" bomb of eleven lines expands to
gigabytes), and nesting deeper than :data:`MAX_YAML_DEPTH` (deep nesting exhausts the
recursion of PyYAML's composer).  :func:`quoted` cuts the values that problem descriptions
quote to :data:`MAX_QUOTED` characters without building the full repr of a huge value.

This module imports only the standard library, PyYAML and :mod:`bicycle_sim.errors`.
"""

from pathlib import Path
import reprlib
from typing import Any

import yaml

from bicycle_sim.errors import ParameterError

#: Largest parameter file read [bytes]; the shipped ones are about 2 KiB.
MAX_FILE_BYTES = 1 << 20
#: Deepest nesting of YAML nodes accepted (the document is 1, ``parameters`` 2, a value 3).
MAX_YAML_DEPTH = 4
#: Longest quotation of a value in a problem description [characters].
MAX_QUOTED = 60

# Bounded repr: a huge or recursive value is never expanded in full.
_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 2, 4, 4, 4
_REPR.maxset = _REPR.maxfrozenset = _REPR.maxdeque = _REPR.maxarray = 4
_REPR.maxstring = _REPR.maxlong = _REPR.maxother = MAX_QUOTED


def quoted(value: Any) -> str:
    """Return a repr of ``value`` cut to :data:`MAX_QUOTED` characters (ending in '...')."""
    try:
        text = repr(value[:MAX_QUOTED]) if isinstance(value, str) else _REPR.repr(value)
    except Exception:   # a repr that fails must not hide the problem being reported
        text = f'<{type(value).__name__}>'
    return clipped(text)


def clipped(text: str) -> str:
    """Return ``text`` cut to :data:`MAX_QUOTED` characters, ending in '...' if cut."""
    return text if len(text) <= MAX_QUOTED else text[:MAX_QUOTED - 3] + '...'


def where(source: str | None, line: int | str | None = None) -> str:
    """Return the ``path:line: `` prefix of a problem (empty when the source is unknown)."""
    if source is None:
        return ''
    return f'{source}:{line}: ' if line else f'{source}: '


class RefusedYAML(Exception):
    """A YAML construct a parameter file may not use; ``mark`` is where it starts."""

    def __init__(self, message, mark):
        super().__init__(message)
        self.mark = mark


class FlatLoader(yaml.SafeLoader):
    """SafeLoader that refuses anchors, aliases and nesting deeper than MAX_YAML_DEPTH.

    Aliases let a short file expand to gigabytes (the "billion laughs" bomb) and deep nesting
    exhausts the recursion of the composer; a parameter file needs neither.  Both are refused
    while composing, before anything is expanded or recursed into.
    """

    _depth = 0

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, 'anchor', None) is not None:
            kind = 'alias' if isinstance(event, yaml.AliasEvent) else 'anchor'
            raise RefusedYAML(f'YAML {kind} {clipped(repr(event.anchor))}: anchors (&name) '
                              'and aliases (*name) are not allowed in a parameter file',
                              event.start_mark)
        if self._depth >= MAX_YAML_DEPTH:
            raise RefusedYAML(f'YAML nested deeper than {MAX_YAML_DEPTH} levels; a parameter '
                              "file is a mapping with a flat 'parameters' mapping",
                              event.start_mark)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def read_yaml(path: Path) -> tuple[Any, dict[str, int], list[str]]:
    """Parse a parameter file.

    Returns the parsed content, the line of each top-level and ``parameters`` key (keyed
    ``'parameterisation'``, ``'parameters.w'``, ...), and the duplicate keys found.  Raises
    :class:`ParameterError` if the file cannot be read or parsed.
    """
    label = str(path)
    try:
        with open(path, 'rb') as stream:
            data = stream.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            raise ParameterError([f'{label}: the file is larger than {MAX_FILE_BYTES} bytes; '
                                  'a parameter file is a few kilobytes'], label)
        text = data.decode('utf-8')
    except FileNotFoundError:
        raise ParameterError([f'{label}: file not found'], label) from None
    except (OSError, UnicodeDecodeError) as error:
        raise ParameterError([f'{label}: cannot read the file: {error}'], label) from None
    loader = FlatLoader(text)
    try:
        node = loader.get_single_node()
        content = None if node is None else loader.construct_document(node)
    except RefusedYAML as error:
        mark = error.mark
        raise ParameterError([f'{where(label, f"{mark.line + 1}:{mark.column + 1}")}'
                              f'{error}'], label) from None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line = f'{mark.line + 1}:{mark.column + 1}' if mark else None
        reason = '; '.join(part for part in (error.context, error.problem) if part)
        raise ParameterError([f'{where(label, line)}YAML syntax error: {reason}'],
                             label) from None
    except yaml.YAMLError as error:
        raise ParameterError([f'{label}: YAML error: {error}'], label) from None
    finally:
        loader.dispose()

    lines: dict[str, int] = {}
    problems: list[str] = []

    def record(mapping_node, prefix):
        for key_node, _ in mapping_node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue
            key = prefix + key_node.value
            line = key_node.start_mark.line + 1
            if key in lines:
                problems.append(f'{where(label, line)}{clipped(key)}: duplicate key (first on '
                                f'line {lines[key]}); each key may appear only once')
            else:
                lines[key] = line

    if isinstance(node, yaml.MappingNode):
        record(node, '')
        # The parameters the constructor kept: those of the last 'parameters' key.
        kept = [value_node for key_node, value_node in node.value
                if isinstance(key_node, yaml.ScalarNode) and key_node.value == 'parameters']
        if kept and isinstance(kept[-1], yaml.MappingNode):
            record(kept[-1], 'parameters.')
    return content, lines, problems
