"""The package's layout: the ROS import boundary, the layering, and size limits.

Layers, lowest first (README "Layout"): ``errors``, ``dynamics``, ``sensors``, ``control``,
``interface``, ``loop``, ``recording``, ``envs``, ``sweep``, ``ros``, ``cli``. A module imports
only from its own layer or lower ones; only ``bicycle_sim.ros`` (and the CLI verbs that start
nodes) may import rclpy or a ROS message package. ``bicycle_sim/__init__.py`` is the public API
facade: it imports from ``dynamics`` and ``errors``, and from ``recording`` lazily (inside a
function).

The modules are found by walking the package directory, so new ones are checked too.
"""

import ast
import json
from pathlib import Path
import subprocess
import sys
import textwrap

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / 'bicycle_sim'
LAYERS = ['errors', 'dynamics', 'sensors', 'control', 'interface', 'loop', 'recording', 'envs',
          'sweep', 'ros', 'cli']
#: Modules that may import ROS: the ROS layer and the CLI verbs that start nodes.
ROS_ALLOWED = ('bicycle_sim.ros', 'bicycle_sim.cli.play', 'bicycle_sim.cli.demo')
#: Top-level names of rclpy and the ROS message packages (and every ``rosidl_*``).
ROS_PACKAGES = ('rclpy', 'builtin_interfaces', 'std_msgs', 'sensor_msgs', 'geometry_msgs',
                'nav_msgs', 'visualization_msgs', 'rosgraph_msgs', 'diagnostic_msgs',
                'std_srvs', 'rcl_interfaces', 'tf2_msgs')
#: What the facade may import: at module level, and inside its functions.
FACADE_IMPORTS = ({'errors', 'dynamics'}, {'errors', 'dynamics', 'recording'})
#: The facade seen from inside the package: the highest layer it reaches.
FACADE_LAYER = LAYERS.index('recording')
MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 80


def modules():
    """{dotted module name: path} of every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        rel = path.relative_to(REPO).with_suffix('')
        parts = list(rel.parts)
        if '__pycache__' in parts:
            continue
        if parts[-1] == '__init__':
            parts.pop()
        out['.'.join(parts)] = path
    return out


def allowed_ros(name):
    return any(name == prefix or name.startswith(prefix + '.') for prefix in ROS_ALLOWED)


# ------------------------------------------------------------------------------------------
# the import boundary

REFUSING_IMPORTER = textwrap.dedent('''
    import importlib
    import json
    import sys
    import traceback

    ROS = set(json.loads(sys.argv[1]))
    attempts = {}        # module under test -> [(refused name, importing bicycle_sim module)]
    current = [None]


    def is_ros(name):
        top = name.partition('.')[0]
        return top in ROS or top.startswith('rosidl_')


    class RefuseRos:
        """A meta path finder that refuses ROS packages and records who asked."""

        def find_spec(self, name, path=None, target=None):
            if not is_ros(name):
                return None
            importer, frame = '?', sys._getframe(1)
            while frame is not None:
                module = frame.f_globals.get('__name__', '')
                if module.split('.')[0] == 'bicycle_sim':
                    importer = module
                    break
                frame = frame.f_back
            attempts.setdefault(current[0], []).append((name, importer))
            raise ImportError(f'{name} refused: the module may not import ROS', name=name)


    for name in [m for m in sys.modules if is_ros(m)]:
        del sys.modules[name]
    sys.meta_path.insert(0, RefuseRos())
    errors = {}
    for module in json.loads(sys.argv[2]):
        current[0] = module
        try:
            importlib.import_module(module)
        except BaseException:
            errors[module] = traceback.format_exc(limit=-3)
    print(json.dumps({'attempts': attempts, 'errors': errors}))
''')


def test_modules_outside_the_ros_layer_import_no_ros_package():
    names = [m for m in modules() if not allowed_ros(m) and not m.endswith('.__main__')]
    assert 'bicycle_sim.dynamics.simulator' in names
    res = subprocess.run([sys.executable, '-c', REFUSING_IMPORTER, json.dumps(ROS_PACKAGES),
                          json.dumps(names)], capture_output=True, text=True, cwd=REPO,
                         timeout=600)
    assert res.returncode == 0, res.stderr
    found = json.loads(res.stdout.strip().splitlines()[-1])
    problems = []
    for module, attempts in found['attempts'].items():
        detail = ', '.join(sorted({f'{name} (from {importer})' for name, importer in attempts}))
        problems.append(f'{module} imports ROS: {detail}')
    for module, error in found['errors'].items():
        if module not in found['attempts']:
            problems.append(f'{module} cannot be imported:\n{error}')
    assert not problems, '\n'.join(problems)


# ------------------------------------------------------------------------------------------
# the layering

def imported_modules(name, path):
    """[(line, dotted name, inside a function)] of every bicycle_sim import of a module."""
    tree = ast.parse(path.read_text(), str(path))
    package = name if path.name == '__init__.py' else name.rpartition('.')[0]
    out = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            nested = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef,
                                                       ast.Lambda))
            if isinstance(child, ast.Import):
                out.extend((child.lineno, alias.name, nested) for alias in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split('.')[:len(package.split('.')) - child.level + 1]
                    source = '.'.join(base + ([child.module] if child.module else []))
                else:
                    source = child.module
                if source == 'bicycle_sim':     # from bicycle_sim import layer | name
                    out.extend((child.lineno, f'bicycle_sim.{alias.name}'
                                if alias.name in LAYERS else 'bicycle_sim', nested)
                               for alias in child.names)
                else:
                    out.append((child.lineno, source, nested))
            visit(child, nested)
    visit(tree, False)
    return [(line, m, f) for line, m, f in out if m.split('.')[0] == 'bicycle_sim']


def layer_of(name):
    """The layer index of a bicycle_sim module (None for the facade itself)."""
    parts = name.split('.')
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else None


def test_no_module_imports_from_a_higher_layer():
    problems = []
    for name, path in modules().items():
        rel = path.relative_to(REPO)
        own = layer_of(name)
        for line, target, in_function in imported_modules(name, path):
            theirs = layer_of(target)
            if own is None and name == 'bicycle_sim':
                allowed = FACADE_IMPORTS[in_function]
                if target == 'bicycle_sim' or LAYERS[theirs] not in allowed:
                    problems.append(f'{rel}:{line}: the facade imports {target}'
                                    + ('' if in_function else ' at module level'))
                continue
            if own is None:
                problems.append(f'{rel}: not in a layer ({", ".join(LAYERS)})')
                break
            if theirs is None:
                theirs, what = FACADE_LAYER, f'{target} (the facade, {LAYERS[FACADE_LAYER]})'
            else:
                what = f'{target} ({LAYERS[theirs]})'
            if theirs > own:
                problems.append(f'{rel}:{line}: {LAYERS[own]} imports from the higher '
                                f'layer: {what}')
    assert not problems, '\n'.join(problems)


# ------------------------------------------------------------------------------------------
# size limits

def test_modules_and_functions_are_within_the_size_limits():
    problems = []
    for path in modules().values():
        rel = path.relative_to(REPO)
        text = path.read_text()
        lines = len(text.splitlines())
        if lines > MAX_MODULE_LINES:
            problems.append(f'{rel}: {lines} lines (limit {MAX_MODULE_LINES})')
        for node in ast.walk(ast.parse(text, str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    problems.append(f'{rel}:{node.lineno}: {node.name}() has {length} lines '
                                    f'(limit {MAX_FUNCTION_LINES})')
    assert not problems, '\n'.join(problems)


@pytest.mark.parametrize('name, allowed', [
    ('bicycle_sim.ros', True), ('bicycle_sim.ros.node', True), ('bicycle_sim.cli.play', True),
    ('bicycle_sim.cli.demo', True), ('bicycle_sim.cli', False), ('bicycle_sim.cli.player', False),
    ('bicycle_sim.rosette', False), ('bicycle_sim.dynamics.simulator', False),
])
def test_the_ros_exemption_covers_only_the_ros_layer_and_node_verbs(name, allowed):
    assert allowed_ros(name) is allowed
