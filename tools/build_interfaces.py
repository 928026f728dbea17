#!/usr/bin/env python3
"""Build the vendored ROS interface packages (interfaces/<pkg>/) into the venv, where missing.

There are no PyPI wheels for some interface packages (tf2_msgs, simulation_interfaces), but the
rosidl generators and ament_cmake are wheels.  For each package under interfaces/ whose Python
module does not import in the target interpreter, this configures, builds and installs it with
CMake and Ninja into that interpreter's prefix (the venv), laid out like the wheels:

* share/<pkg>/ (msg/srv/action definitions, .idl, .json type descriptions, CMake config),
* lib/lib<pkg>__rosidl_*.so (the C/C++ type supports; lib/ is on the LD_LIBRARY_PATH that the
  ROS wheels' start-up hook sets, and the libraries carry an $ORIGIN RPATH as well),
* lib/pythonX.Y/site-packages/<pkg>/ (the Python package and its type support modules).

Type supports (--typesupports): ``python`` (the default) generates only what rclpy on
rmw_fastrtps_cpp (the project's rmw) uses: the C structs and type descriptions, the Python
package, the C type support dispatch, the Fast DDS C type support, and the C introspection type
support (rmw_fastrtps_cpp builds the DDS type object from it: without it a publisher fails with
"failed to register type object"); not the C++ headers and type supports, which Python never
loads (about half the build time); and the type support libraries are unity builds (a third
of the rest; interfaces_fixup.cmake).  ``all`` is every generator that rosidl_default_generators
registers, as a colcon build makes them (for C++ code using the messages, or another rmw such
as rmw_cyclonedds_cpp); it is the default where the prefixes list an rmw implementation other
than rmw_fastrtps_cpp.  An earlier build of ``all`` serves ``python`` too.

A package that already imports (a full ROS install, or an earlier run) is left alone, unless
this script installed it from different vendored files or type supports (then it is rebuilt).
What each build installed is listed in share/<pkg>/vendored_install_manifest.txt; --uninstall
removes exactly those files.  Build trees go to build/interfaces/<pkg>/; the packages build
side by side (--jobs each).

Usage: python tools/build_interfaces.py [--python PY] [--jobs N] [--typesupports python|all]
       [--force] [--uninstall] [PKG...]
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
from pathlib import Path
import shutil
import subprocess
import sys
import threading
import time

REPO = Path(__file__).resolve().parents[1]
INTERFACES = REPO / 'interfaces'
BUILD_ROOT = REPO / 'build' / 'interfaces'
FIXUP = Path(__file__).resolve().parent / 'interfaces_fixup.cmake'
MANIFEST = 'vendored_install_manifest.txt'
STAMP = 'vendored_source.sha256'
SUBMODULES = ('msg', 'srv', 'action')
INSTALL_LOCK = threading.Lock()
#: --typesupports python: the generators left out (rosidl registers all it finds; see
#: interfaces_fixup.cmake): C++ only.
CPP_GENERATORS = ('rosidl_generator_cpp', 'rosidl_typesupport_cpp',
                  'rosidl_typesupport_fastrtps_cpp', 'rosidl_typesupport_introspection_cpp')
#: rmw implementations served by --typesupports python (rmw_implementation is the dispatcher).
PYTHON_RMWS = {'rmw_fastrtps_cpp', 'rmw_implementation'}


class BuildError(Exception):
    """A failure reported as one line."""


def vendored_packages(names=()):
    """The vendored package directories (all, or those named)."""
    found = {p.name: p for p in sorted(INTERFACES.iterdir()) if (p / 'package.xml').is_file()}
    unknown = sorted(set(names) - set(found))
    if unknown:
        raise BuildError(f'no vendored package {", ".join(unknown)} under {INTERFACES}')
    return [found[n] for n in (names or found)]


def source_digest(pkg_dir, typesupports='all'):
    """sha256 over the vendored package's files (names and contents) and the type supports."""
    digest = hashlib.sha256()
    if typesupports != 'all':   # builds of 'all' keep the stamps they had before the option
        digest.update(f'typesupports={typesupports}'.encode() + b'\0')
    for path in sorted(p for p in pkg_dir.rglob('*') if p.is_file()):
        digest.update(path.relative_to(pkg_dir).as_posix().encode() + b'\0')
        digest.update(path.read_bytes() + b'\0')
    return digest.hexdigest()


def probe(python, pkg_dir):
    """Whether the package's Python modules import (with their C type supports) in ``python``."""
    subs = [s for s in SUBMODULES if any((pkg_dir / s).glob('*.' + s))]
    code = (
        'import importlib, sys\n'
        f'for sub in {subs!r}:\n'
        f'    mod = importlib.import_module({pkg_dir.name!r} + "." + sub)\n'
        '    kinds = [getattr(mod, n) for n in dir(mod) if n[:1].isupper()]\n'
        '    kinds[0].__class__.__import_type_support__()\n')
    result = subprocess.run([python, '-c', code], capture_output=True, text=True)
    return result.returncode == 0


def python_info(python):
    """The target interpreter's prefix, include directory and site-packages."""
    code = ('import json, sys, sysconfig; print(json.dumps({"prefix": sys.prefix, '
            '"include": sysconfig.get_paths()["include"], '
            '"purelib": sysconfig.get_paths()["purelib"]}))')
    result = subprocess.run([python, '-c', code], capture_output=True, text=True)
    if result.returncode != 0:
        raise BuildError(f'cannot run {python}: {result.stderr.strip().splitlines()[-1:]}')
    return json.loads(result.stdout.strip().splitlines()[-1])


def default_typesupports(prefix):
    """'python' unless a prefix (this one, AMENT_PREFIX_PATH) has another rmw than Fast DDS."""
    prefixes = [Path(prefix)] + [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(
        os.pathsep) if p]
    rmws = {f.name for p in prefixes
            for f in (p / 'share' / 'ament_index' / 'resource_index' / 'rmw_typesupport_c').glob(
                '*')}
    return 'python' if rmws <= PYTHON_RMWS else 'all'


def typesupport_options(typesupports):
    """The CMake options of ``--typesupports``."""
    if typesupports == 'all':
        return []
    return [f'-DVENDORED_INTERFACES_SKIP_GENERATORS={";".join(CPP_GENERATORS)}',
            '-DVENDORED_INTERFACES_UNITY_BUILD=ON']


def require_tools(prefix, info):
    """Fail with one line if a build tool or the ROS build packages are missing."""
    for tool, hint in (('cmake', 'cmake'), ('ninja', 'ninja-build')):
        if shutil.which(tool) is None:
            raise BuildError(f'{tool} not found on PATH (apt-get install {hint})')
    cc = os.environ.get('CC') or next((c for c in ('cc', 'gcc', 'clang') if shutil.which(c)), '')
    cxx = os.environ.get('CXX') or next(
        (c for c in ('c++', 'g++', 'clang++') if shutil.which(c)), '')
    if not cc or not shutil.which(cc.split()[0]):
        raise BuildError('no C compiler found (apt-get install gcc, or set CC)')
    if not cxx or not shutil.which(cxx.split()[0]):
        raise BuildError('no C++ compiler found (apt-get install g++, or set CXX)')
    if not (Path(info['include']) / 'Python.h').is_file():
        raise BuildError(f'Python.h not found in {info["include"]} (install the Python headers)')
    for pkg in ('ament_cmake', 'rosidl_default_generators', 'python_cmake_module'):
        if not (prefix / 'share' / pkg).is_dir():
            raise BuildError(f'{pkg} is not installed in {prefix} '
                             '(pip install -r requirements/runtime.txt)')


def run(cmd, log, env):
    """Run a build step, its output appended to ``log``; fail with the log's last line."""
    with open(log, 'a') as out:
        out.write('$ ' + ' '.join(map(str, cmd)) + '\n')
        out.flush()
        code = subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, env=env).returncode
    if code != 0:
        lines = [ln for ln in Path(log).read_text(errors='replace').splitlines() if ln.strip()]
        error = next((ln.strip() for ln in lines if 'Error' in ln or 'error:' in ln),
                     lines[-1] if lines else '')
        raise BuildError(f'{Path(cmd[0]).name} failed ({error}); see {log}')


def build(python, info, pkg_dir, jobs, typesupports, before_install=None):
    """Configure, build and install one package; return the seconds it took.

    ``before_install()`` runs between the build and the install (removing an earlier install:
    the package is missing from the prefix for about a second, not for the whole build).
    """
    prefix = Path(info['prefix'])
    name = pkg_dir.name
    build_dir = BUILD_ROOT / name
    if build_dir.exists():
        shutil.rmtree(build_dir)
    build_dir.mkdir(parents=True)
    log = build_dir / 'build.log'
    env = dict(os.environ)
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(
        [str(prefix)] + [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p])
    env['CMAKE_PREFIX_PATH'] = os.pathsep.join(
        [str(prefix)] + [p for p in env.get('CMAKE_PREFIX_PATH', '').split(os.pathsep) if p])
    t0 = time.monotonic()
    run(['cmake', '-G', 'Ninja', '-S', str(pkg_dir), '-B', str(build_dir),
         '-DCMAKE_BUILD_TYPE=Release',
         f'-DCMAKE_INSTALL_PREFIX={prefix}',
         '-DCMAKE_INSTALL_LIBDIR=lib',
         # lib/ finds its siblings, lib/pythonX.Y/site-packages/<pkg>/ finds lib/
         '-DCMAKE_INSTALL_RPATH=$ORIGIN;$ORIGIN/../../..',
         '-DBUILD_TESTING=OFF',
         f'-DCMAKE_PROJECT_INCLUDE={FIXUP}',
         f'-DPython3_EXECUTABLE={python}',
         f'-DPython3_INCLUDE_DIR={info["include"]}',
         f'-DPYTHON_EXECUTABLE={python}',
         *typesupport_options(typesupports)], log, env)
    run(['cmake', '--build', str(build_dir), '--parallel', str(jobs)], log, env)
    with INSTALL_LOCK:   # one package at a time changes the prefix (uninstall prunes dirs)
        if before_install is not None:
            before_install()
        run(['cmake', '--install', str(build_dir)], log, env)
    installed = (build_dir / 'install_manifest.txt').read_text().split()
    share = prefix / 'share' / name
    (share / MANIFEST).write_text('\n'.join(installed + [str(share / MANIFEST),
                                                         str(share / STAMP)]) + '\n')
    (share / STAMP).write_text(source_digest(pkg_dir, typesupports) + '\n')
    return time.monotonic() - t0


def up_to_date(python, prefix, pkg_dir, typesupports):
    """Whether ``pkg_dir`` needs no build: it imports, and is either not ours (a full ROS
    install) or built here from these files, with these type supports or all of them."""
    stamp = prefix / 'share' / pkg_dir.name / STAMP
    if stamp.is_file() and stamp.read_text().strip() not in {
            source_digest(pkg_dir, typesupports), source_digest(pkg_dir)}:
        return False
    return probe(python, pkg_dir)


def build_one(python, info, pkg_dir, jobs, typesupports):
    """Build and install ``pkg_dir`` in place of an earlier install of ours; the seconds."""
    prefix = Path(info['prefix'])
    name = pkg_dir.name
    ours = (prefix / 'share' / name / STAMP).is_file()
    seconds = build(python, info, pkg_dir, jobs, typesupports,
                    (lambda: uninstall(prefix, name)) if ours else None)
    if not probe(python, pkg_dir):
        raise BuildError(f'{name} was installed into {prefix} but does not import')
    return seconds


def uninstall(prefix, name):
    """Remove the files this script installed for ``name``; return how many."""
    manifest = prefix / 'share' / name / MANIFEST
    if not manifest.is_file():
        return 0
    files = [Path(line) for line in manifest.read_text().split()]
    removed = 0
    for path in files:
        if prefix not in path.parents:
            continue  # never outside the prefix
        if path.is_file() or path.is_symlink():
            path.unlink()
            removed += 1
    # empty directories the install left behind (deepest first), inside the prefix only
    dirs = {p.parent for p in files}
    for d in sorted({a for d in dirs for a in [d, *d.parents] if prefix in a.parents},
                    key=lambda p: len(p.parts), reverse=True):
        try:
            d.rmdir()
        except OSError:
            pass
    for cache in (Path(prefix) / 'lib').glob(f'python*/site-packages/{name}'):
        if cache.is_dir() and not any(p.is_file() and p.suffix != '.pyc'
                                      for p in cache.rglob('*')):
            shutil.rmtree(cache)
    return removed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('packages', nargs='*', help='vendored packages (default: all)')
    parser.add_argument('--python', default=sys.executable,
                        help='the interpreter to install for (default: this one)')
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 2)
    parser.add_argument('--typesupports', choices=('python', 'all'), default=None,
                        help='python: what rclpy on rmw_fastrtps_cpp needs (the default, unless '
                        'another rmw is installed); all: every rosidl generator (C++ too)')
    parser.add_argument('--force', action='store_true',
                        help='rebuild even where the package imports')
    parser.add_argument('--uninstall', action='store_true',
                        help='remove what this script installed, and build nothing')
    args = parser.parse_args(argv)
    try:
        packages = vendored_packages(args.packages)
        info = python_info(args.python)
        prefix = Path(info['prefix'])
        if args.uninstall:
            for pkg_dir in packages:
                count = uninstall(prefix, pkg_dir.name)
                print(f'build_interfaces: {pkg_dir.name}: removed {count} files')
            return 0
        typesupports = args.typesupports or default_typesupports(prefix)
        todo = [pkg_dir for pkg_dir in packages
                if args.force or not up_to_date(args.python, prefix, pkg_dir, typesupports)]
        if todo:
            require_tools(prefix, info)
        # The packages are independent: built side by side (each build leaves one core idle
        # much of the time, in its configure step and single-threaded generators).
        with concurrent.futures.ThreadPoolExecutor(max(1, len(todo))) as pool:
            builds = [pool.submit(build_one, args.python, info, pkg_dir, args.jobs,
                                  typesupports) for pkg_dir in todo]
            for pkg_dir, future in zip(todo, builds):
                seconds = future.result()
                print(f'build_interfaces: built and installed {pkg_dir.name} ({typesupports} '
                      f'type supports) into {prefix} in {seconds:.1f} s', flush=True)
    except BuildError as exc:
        print(f'build_interfaces: error: {exc}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
