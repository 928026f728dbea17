"""package.xml: format 3, valid for catkin_pkg, and every dependency declared and resolvable.

So that ``rosdep install --from-paths src --ignore-src`` in a ROS 2 Jazzy workspace installs
what the package imports, and nothing it declares is unknown to rosdep or bloom:

* catkin_pkg (the parser of colcon, rosdep and bloom) parses package.xml and validates it with
  no error and no warning; format 3, ament_python, BSD-3-Clause, setup.py's version; only
  exec_depend and test_depend, none twice (REP 149: a test_depend repeats no exec_depend).
* Every dependency is a package released in Jazzy (a repository's ``release: packages:``, or
  the repository's own name where it lists none) or a rosdep key that resolves, by REP 111's
  lookup as rosdep does it, to at least one package on Ubuntu noble and on Debian bookworm
  (Jazzy's apt platforms; RHEL 9 is not checked).  The rosdistro data are a copy in
  test/data/rosdistro/ (README.md there), so no network or rosdistro checkout is needed.
* An AST scan of bicycle_sim/**/*.py and launch/*.py (run time) and test/**/*.py finds every
  imported top-level name outside the standard library (``sys.stdlib_module_names``), other
  than bicycle_sim and the tests' local helpers (a module of that name in test/ or
  benchmarks/), including literal ``pytest.importorskip('x')`` and
  ``importlib.import_module('x')``.  Each maps through :data:`DEPENDS` to an exec_depend if
  run-time code imports it, to a test_depend if only tests do; or it is in
  :data:`NO_ROSDEP_KEY`: no rosdep key has it (checked in the data), package.xml names it in a
  comment, and run-time code imports it only off the required import path.
* The required import path: what the console scripts' modules (setup.py), every
  bicycle_sim.cli module (``bicycle_sim`` imports each verb module to build its parser) and the
  launch files import at module level, outside functions and try statements, transitively
  through bicycle_sim's modules and packages.  A library imported there is needed to start the
  node, the controller, the command or a launch, so it must be a declared exec_depend.
* No stale entries: each DEPENDS / NO_ROSDEP_KEY import is found by the scan, each
  :data:`NOT_IMPORTED` reason still holds, and each declared dependency is the target of one of
  them with the right kind.
* The data are what their README says: the verbatim copies have its SHA-256, the trimmed
  distribution.yaml names its source's.
"""

import ast
import functools
import hashlib
import importlib.metadata
from pathlib import Path
import re
import sys
import xml.dom.minidom

from catkin_pkg.package import parse_package
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'bicycle_sim'
DATA = REPO / 'test' / 'data' / 'rosdistro'
#: Jazzy's platforms whose installers (apt, pip) rosdep uses: (os name, version codename).
APT_PLATFORMS = (('ubuntu', 'noble'), ('debian', 'bookworm'))
#: rosdep's installer keys on those platforms, in its order of precedence.
INSTALLERS = ('apt', 'pip', 'source')
RUNTIME_GLOBS = ('bicycle_sim/**/*.py', 'launch/*.py')
TEST_GLOBS = ('test/**/*.py',)
#: Directories whose modules the tests import as local helpers (conftest, reference_values,
#: test_foxglove_view; previous_model from benchmarks/).
LOCAL_DIRS = ('test', 'benchmarks')
#: Nodes below which an import runs only when called or may fail: not on the required path.
LAZY_SCOPES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.Try, ast.TryStar)

#: Import name -> the depend that provides it (a Jazzy package or a rosdep key).
DEPENDS = {
    # ROS 2 packages released in Jazzy: the Python package is named as the ROS package.
    'action_msgs': 'action_msgs',
    'ament_index_python': 'ament_index_python',
    'builtin_interfaces': 'builtin_interfaces',
    'diagnostic_msgs': 'diagnostic_msgs',
    'geometry_msgs': 'geometry_msgs',
    'launch': 'launch',
    'launch_ros': 'launch_ros',
    'nav_msgs': 'nav_msgs',
    'rcl_interfaces': 'rcl_interfaces',
    'rclpy': 'rclpy',
    'rosgraph_msgs': 'rosgraph_msgs',
    'rosidl_parser': 'rosidl_parser',
    'sensor_msgs': 'sensor_msgs',
    'simulation_interfaces': 'simulation_interfaces',
    'std_msgs': 'std_msgs',
    'std_srvs': 'std_srvs',
    'tf2_msgs': 'tf2_msgs',
    'visualization_msgs': 'visualization_msgs',
    # Libraries, by rosdep key.
    'catkin_pkg': 'python3-catkin-pkg-modules',
    'gymnasium': 'python3-gymnasium-pip',
    'lz4': 'mcap-ros2-support',          # no key of its own: see PIP_CHAINS
    'matplotlib': 'python3-matplotlib',
    'mcap': 'mcap-ros2-support',         # no key of its own: see PIP_CHAINS
    'mcap_ros2': 'mcap-ros2-support',
    'numpy': 'python3-numpy',
    'pandas': 'python3-pandas',
    'pytest': 'python3-pytest',
    'rosbags': 'python3-rosbags-pip',
    'scipy': 'python3-scipy',
    'sympy': 'python3-sympy',
    'websockets': 'python3-websockets',
    'yaml': 'python3-yaml',
    'yourdfpy': 'python3-yourdfpy-pip',
    'zstandard': 'mcap-ros2-support',    # no key of its own: see PIP_CHAINS
}
#: Import name -> pip distribution, for libraries that no rosdep key installs (not declared).
NO_ROSDEP_KEY = {
    'bicycleparameters': 'bicycleparameters',
    'distributed': 'distributed',
    'dtk': 'DynamicistToolKit',
    'foxglove': 'foxglove-sdk',
    'pyarrow': 'pyarrow',
    'pydy': 'pydy',
}
#: Libraries mapped to another library's pip key: the chain of pip distributions, each
#: requiring the next (Requires-Dist), from the key's pip package to the library.
PIP_CHAINS = {
    'mcap': ('mcap-ros2-support', 'mcap'),
    'lz4': ('mcap-ros2-support', 'mcap', 'lz4'),
    'zstandard': ('mcap-ros2-support', 'mcap', 'zstandard'),
}
#: Declared depends that no import asks for: depend -> (kind, glob of the files that need it,
#: text each of those files contains).
NOT_IMPORTED = {
    # `ros2 launch bicycle_sim <file>` runs the installed launch files.
    'ros2launch': ('exec', 'launch/*.launch.py', 'generate_launch_description'),
    # test/test_lint.py runs flake8 with setup.cfg's plugins' options.
    'python3-flake8': ('test', 'test/test_lint.py', "'flake8'"),
    'python3-flake8-import-order': ('test', 'setup.cfg', 'import-order-style'),
    'python3-flake8-quotes': ('test', 'setup.cfg', 'inline-quotes'),
}


def load_yaml(path):
    loader = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
    with open(path, encoding='utf-8') as f:
        return yaml.load(f, Loader=loader)


@functools.lru_cache(maxsize=None)
def rosdep_rules():
    """Key -> rules of rosdistro's rosdep/base.yaml and rosdep/python.yaml.

    Where both have a key (mercurial), base.yaml's: it is listed first in rosdep's default
    sources (20-default.list), and the first source that has a key defines it.
    """
    return {**load_yaml(DATA / 'python.yaml'), **load_yaml(DATA / 'base.yaml')}


@functools.lru_cache(maxsize=None)
def jazzy_packages():
    """Names of the packages released in Jazzy."""
    repositories = load_yaml(DATA / 'jazzy_distribution.yaml')['repositories']
    return frozenset(name for repo, entry in repositories.items()
                     for name in entry['release'].get('packages', [repo]))


@functools.lru_cache(maxsize=None)
def package():
    return parse_package(str(REPO / 'package.xml'))


def depends(kind):
    """Names of the package's ``<kind>_depend`` elements."""
    return [d.name for d in getattr(package(), f'{kind}_depends')]


def resolve(rules, os_name, os_version):
    """(installer, packages) that rosdep installs for a key's rules on one platform, or None.

    REP 111 as rosdep's lookup does it (rosdep2.lookup.RosdepDefinition.get_rule_for_platform):
    the OS name, else the wildcard OS ``'*'`` (whose rule must name an installer); then an
    installer key, else the version codename, else the wildcard version, then optionally an
    installer key; a null rule means unavailable.  Without an installer key, apt.
    """
    if os_name in rules:
        data = rules[os_name]
    elif isinstance(rules.get('*'), dict):
        data = rules['*']
    else:
        return None
    installer = 'apt'
    if isinstance(data, dict):
        key = next((k for k in INSTALLERS if k in data), None)
        if key is not None:
            installer, data = key, data[key]
        else:
            if os_version in data:
                data = data[os_version]
            elif '*' in data:
                data = data['*']
            else:
                return None
            if isinstance(data, dict):
                key = next((k for k in INSTALLERS if k in data), None)
                if key is not None:
                    installer, data = key, data[key]
    if data is None:
        return None
    if isinstance(data, dict):
        data = data.get('packages', [])
    return installer, [data] if isinstance(data, str) else list(data)


def module_name(path):
    """Dotted module name of a repository file (its stem outside the package)."""
    parts = path.relative_to(REPO).with_suffix('').parts
    if parts[0] != PACKAGE:
        return parts[-1]
    return '.'.join(parts[:-1] if parts[-1] == '__init__' else parts)


def imports_of(path):
    """(module, names imported from it, lazy) of each import of the Python file ``path``.

    ``lazy``: inside a function, lambda or try statement.  Relative imports are resolved.
    Literal ``x.importorskip('m')`` and ``x.import_module('m')`` calls count as ``import m``.
    """
    tree = ast.parse(path.read_text(encoding='utf-8'), str(path))
    is_package = path.name == '__init__.py'
    found = []

    def visit(node, lazy):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Import):
                found.extend((alias.name, (), lazy) for alias in child.names)
            elif isinstance(child, ast.ImportFrom):
                module = child.module or ''
                if child.level:
                    here = module_name(path).split('.')
                    base = here[:len(here) - child.level + is_package]
                    module = '.'.join(base + ([module] if module else []))
                found.append((module, tuple(a.name for a in child.names), lazy))
            elif (isinstance(child, ast.Call) and isinstance(child.func, ast.Attribute)
                  and child.func.attr in ('importorskip', 'import_module') and child.args
                  and isinstance(child.args[0], ast.Constant)
                  and isinstance(child.args[0].value, str)):
                found.append((child.args[0].value, (), lazy))
            visit(child, lazy or isinstance(child, LAZY_SCOPES))

    visit(tree, False)
    return found


def files(globs):
    return sorted({p for pattern in globs for p in REPO.glob(pattern)})


def module_file(name):
    """The file of the bicycle_sim module or package ``name``, or None."""
    base = REPO.joinpath(*name.split('.'))
    for path in (base.with_suffix('.py'), base / '__init__.py'):
        if path.is_file():
            return path
    return None


def required_files():
    """The files on the required import path (see the module docstring)."""
    setup = ast.parse((REPO / 'setup.py').read_text(encoding='utf-8'))
    scripts = [node.values[node.keys.index(key)] for node in ast.walk(setup)
               if isinstance(node, ast.Dict) for key in node.keys
               if isinstance(key, ast.Constant) and key.value == 'console_scripts']
    assert len(scripts) == 1, 'setup.py: one console_scripts list expected'
    roots = [module_file(ast.literal_eval(s).split('=')[1].split(':')[0].strip())
             for s in scripts[0].elts]
    assert None not in roots, 'setup.py: a console script module is missing'
    queue = roots + files(['bicycle_sim/cli/*.py', 'launch/*.py'])
    seen = set(queue)
    while queue:
        for module, names, lazy in imports_of(queue.pop()):
            if lazy or module.split('.')[0] != PACKAGE:
                continue
            parts = module.split('.')
            candidates = ['.'.join(parts[:i]) for i in range(1, len(parts) + 1)]
            candidates += [f'{module}.{name}' for name in names]
            for path in map(module_file, candidates):
                if path is not None and path not in seen:
                    seen.add(path)
                    queue.append(path)
    return seen


def third_party(path, name):
    """True if ``name`` (a top-level import name in ``path``) is not stdlib, package or local."""
    if name in sys.stdlib_module_names or name == PACKAGE:
        return False
    in_package = path.relative_to(REPO).parts[0] == PACKAGE
    return in_package or not any((REPO / d / f'{name}.py').is_file() for d in LOCAL_DIRS)


def scan(globs):
    """Top-level third-party import name -> [(file, lazy)] of the files of ``globs``."""
    found = {}
    for path in files(globs):
        for module, _, lazy in imports_of(path):
            name = module.split('.')[0]
            if third_party(path, name):
                found.setdefault(name, []).append((path, lazy))
    return found


def comments():
    """Text of package.xml's XML comments."""
    doc = xml.dom.minidom.parse(str(REPO / 'package.xml'))
    out = []

    def visit(node):
        for child in node.childNodes:
            if child.nodeType == child.COMMENT_NODE:
                out.append(child.data)
            visit(child)

    visit(doc)
    return '\n'.join(out)


def normalise(distribution):
    """PEP 503 normalised name of a pip distribution."""
    return re.sub(r'[-_.]+', '-', distribution).lower()


def test_package_xml_parses_and_validates():
    pkg = package()
    warnings = []
    pkg.validate(warnings=warnings)
    assert warnings == []
    assert pkg.package_format == 3
    assert pkg.name == PACKAGE
    assert pkg.get_build_type() == 'ament_python'
    assert pkg.licenses == ['BSD-3-Clause']
    version = re.search(r"version='([^']+)'", (REPO / 'setup.py').read_text()).group(1)
    assert pkg.version == version
    for kind in ('build', 'buildtool', 'build_export', 'buildtool_export', 'doc'):
        assert depends(kind) == [], f'{kind}_depend: ament_python builds with setuptools alone'
    exec_depends, test_depends = depends('exec'), depends('test')
    assert len(set(exec_depends)) == len(exec_depends), 'an exec_depend is declared twice'
    assert len(set(test_depends)) == len(test_depends), 'a test_depend is declared twice'
    assert not set(exec_depends) & set(test_depends), 'a test_depend repeats an exec_depend'


def test_resolve_follows_rep_111():
    # Real entries of each form (so the resolution below can fail).
    rules = rosdep_rules()
    assert resolve(rules['python3-numpy'], 'ubuntu', 'noble') == ('apt', ['python3-numpy'])
    assert resolve(rules['mcap-ros2-support'], 'debian', 'bookworm') == (
        'pip', ['mcap-ros2-support'])
    # Version wildcard below an installer-less OS entry, and a version ruled out by null.
    assert resolve(rules['python3-gymnasium-pip'], 'ubuntu', 'noble') == ('pip', ['gymnasium'])
    assert resolve(rules['python3-gymnasium-pip'], 'ubuntu', 'focal') is None
    # Wildcard OS (REP 111's OS_NAME '*').
    assert resolve(rules['python3-yourdfpy-pip'], 'debian', 'bookworm') == ('pip', ['yourdfpy'])
    # An installer below a version; a key for one other version only.
    assert resolve(rules['python3-flake8-quotes'], 'debian', 'bullseye') == (
        'pip', ['flake8-quotes'])
    assert resolve(rules['python3-colcon-meson'], 'ubuntu', 'noble') is None


def test_every_depend_is_released_in_jazzy_or_a_resolvable_rosdep_key():
    rules, released = rosdep_rules(), jazzy_packages()
    problems = []
    for name in depends('exec') + depends('test'):
        if name in released:
            continue
        if name not in rules:
            problems.append(f'{name}: neither a Jazzy package nor a rosdep key')
            continue
        for os_name, os_version in APT_PLATFORMS:
            resolved = resolve(rules[name], os_name, os_version)
            if resolved is None or not resolved[1]:
                problems.append(f'{name}: rosdep installs nothing on {os_name} {os_version}')
    assert problems == []


def test_required_path_follows_module_level_imports():
    required = required_files()
    assert REPO / 'bicycle_sim' / 'ros' / 'node.py' in required
    assert REPO / 'bicycle_sim' / 'ros' / '__init__.py' in required
    names = {module.split('.')[0] for path in required
             for module, _, lazy in imports_of(path) if not lazy}
    assert {'rclpy', 'numpy', 'launch_ros'} <= names


def test_imports_of_classifies_imports(tmp_path):
    source = tmp_path / 'example.py'
    source.write_text('import os, numpy.linalg\n'
                      'from bicycle_sim.a import b\n'
                      'def f():\n'
                      '    import scipy\n'
                      'try:\n'
                      '    import pydy\n'
                      'except ImportError:\n'
                      '    pass\n'
                      "yourdfpy = pytest.importorskip('yourdfpy')\n")
    assert imports_of(source) == [('os', (), False), ('numpy.linalg', (), False),
                                  ('bicycle_sim.a', ('b',), False), ('scipy', (), True),
                                  ('pydy', (), True), ('yourdfpy', (), False)]


def test_every_runtime_import_is_an_exec_depend_or_optional_without_a_key():
    required = required_files()
    exec_depends = set(depends('exec'))
    problems = []
    for name, sites in sorted(scan(RUNTIME_GLOBS).items()):
        where = sites[0][0].relative_to(REPO)
        if name in DEPENDS:
            if DEPENDS[name] not in exec_depends:
                problems.append(f'{name} ({where}): {DEPENDS[name]} is not an exec_depend')
        elif name in NO_ROSDEP_KEY:
            problems += [f'{name}: imported on the required path by {p.relative_to(REPO)}'
                         for p, lazy in sites if not lazy and p in required]
        else:
            problems.append(f'{name} ({where}): not in DEPENDS or NO_ROSDEP_KEY')
    assert problems == []


def test_every_test_only_import_is_a_test_depend():
    runtime = scan(RUNTIME_GLOBS)
    test_depends = set(depends('test'))
    problems = []
    for name, sites in sorted(scan(TEST_GLOBS).items()):
        if name in runtime or name in NO_ROSDEP_KEY:
            continue
        where = sites[0][0].relative_to(REPO)
        if name not in DEPENDS:
            problems.append(f'{name} ({where}): not in DEPENDS or NO_ROSDEP_KEY')
        elif DEPENDS[name] not in test_depends:
            problems.append(f'{name} ({where}): {DEPENDS[name]} is not a test_depend')
    assert problems == []


def test_no_stale_entries_and_every_depend_accounted_for():
    runtime, tests = scan(RUNTIME_GLOBS), scan(TEST_GLOBS)
    stale = [name for name in sorted(set(DEPENDS) | set(NO_ROSDEP_KEY))
             if name not in runtime and name not in tests]
    assert stale == [], 'imported nowhere'
    wanted = {'exec': {DEPENDS[n] for n in runtime if n in DEPENDS},
              'test': {DEPENDS[n] for n in tests if n in DEPENDS and n not in runtime}}
    for depend, (kind, pattern, text) in NOT_IMPORTED.items():
        paths = files([pattern])
        assert paths, f'{depend}: no file {pattern}'
        for path in paths:
            assert text in path.read_text(encoding='utf-8'), f'{depend}: {path} lacks {text!r}'
        wanted[kind].add(depend)
    wanted['test'] -= wanted['exec']
    assert sorted(depends('exec')) == sorted(wanted['exec'])
    assert sorted(depends('test')) == sorted(wanted['test'])


def keys_installing(module, distribution):
    """rosdep keys named for a Python library, or installing it on noble (pip: its
    distribution; apt: python3-<distribution> or python3-<module>)."""
    wanted = normalise(distribution)
    names = {f'python3-{module}', f'python3-{wanted}', f'{wanted}-pip', f'python3-{wanted}-pip'}
    packages = {'pip': {wanted}, 'apt': {f'python3-{wanted}', f'python3-{normalise(module)}'}}
    found = sorted(names & set(rosdep_rules()))
    for key, rules in rosdep_rules().items():
        resolved = resolve(rules, 'ubuntu', 'noble') if isinstance(rules, dict) else None
        if resolved and packages.get(resolved[0], set()) & {normalise(p) for p in resolved[1]}:
            found.append(key)
    return sorted(set(found))


def test_libraries_without_a_key_have_none_and_are_documented():
    # The search finds keys that exist: by name, by pip package, by apt package.
    assert keys_installing('gymnasium', 'gymnasium') == ['python3-gymnasium-pip']
    assert keys_installing('mcap_ros2', 'mcap-ros2-support') == ['mcap-ros2-support']
    assert keys_installing('yaml', 'PyYAML') == ['python3-yaml']
    text = comments()
    for module, distribution in NO_ROSDEP_KEY.items():
        assert re.search(rf'(?<![\w-]){re.escape(distribution)}(?![\w-])', text), (
            f'{distribution} is not named in a package.xml comment')
        assert keys_installing(module, distribution) == [], distribution


def test_pip_chains_lead_from_the_key_to_the_library():
    rules = rosdep_rules()
    for module, chain in PIP_CHAINS.items():
        key = DEPENDS[module]
        assert resolve(rules[key], 'ubuntu', 'noble') == ('pip', [chain[0]])
        assert keys_installing(module, chain[-1]) == [], f'{module} has a key of its own'
        for parent, child in zip(chain, chain[1:]):
            try:
                requires = importlib.metadata.requires(parent) or []
            except importlib.metadata.PackageNotFoundError:
                pytest.skip(f'{parent} is not installed')
            names = {normalise(re.match(r'[A-Za-z0-9._-]+', r).group()) for r in requires
                     if 'extra ==' not in r}
            assert normalise(child) in names, f'{parent} does not require {child}'


def test_rosdistro_data_are_the_files_the_readme_names():
    rows = re.findall(r'^\| `([^`]+)` \| `[^`]+` \(sha256 `([0-9a-f]{64})`\) \| (\w+)',
                      (DATA / 'README.md').read_text(encoding='utf-8'), flags=re.M)
    assert sorted(name for name, _, _ in rows) == sorted(
        p.name for p in DATA.iterdir() if p.name != 'README.md')
    for name, digest, how in rows:
        data = (DATA / name).read_bytes()
        if how == 'verbatim':
            assert hashlib.sha256(data).hexdigest() == digest, name
        else:
            assert f'(sha256 {digest})'.encode() in data.splitlines()[1], name
