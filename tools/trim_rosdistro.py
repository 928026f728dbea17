"""Regenerate test/data/rosdistro/ (read by test/test_package_xml.py) from a rosdistro checkout.

``tools/trim_rosdistro.py [SOURCE]``: SOURCE is a clone of https://github.com/ros/rosdistro
(``rosdep/base.yaml``, ``rosdep/python.yaml``, ``jazzy/distribution.yaml``) or a directory with
the same files flattened as ``rosdep_base.yaml``, ``rosdep_python.yaml`` and
``jazzy_distribution.yaml`` (default: /work/shared/reference/rosdistro, the project machine's
copy).  rosdistro's LICENSE (BSD 3-Clause) and the two rosdep files are copied byte for
byte (each rosdep file is under 300 KB, and the test's check that a library has no rosdep key
needs every key).  Of Jazzy's distribution.yaml only what says which packages are released is
kept: ``release_platforms`` and, for each repository with a release version, its ``release``
``version`` and ``packages`` (a repository without a ``packages`` list releases one package of
its own name); a ``release`` entry without a version is not a release and is dropped.  The
SHA-256 of each source file is printed for the README beside the copies.
"""

import argparse
import hashlib
import pathlib
import sys

import yaml

REPO = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_SOURCE = pathlib.Path('/work/shared/reference/rosdistro')
OUTPUT = REPO / 'test' / 'data' / 'rosdistro'
#: Output name -> (path in a rosdistro clone, flattened name).
FILES = {
    'base.yaml': ('rosdep/base.yaml', 'rosdep_base.yaml'),
    'python.yaml': ('rosdep/python.yaml', 'rosdep_python.yaml'),
    'jazzy_distribution.yaml': ('jazzy/distribution.yaml', 'jazzy_distribution.yaml'),
    'LICENSE': ('LICENSE', 'LICENSE'),
}


def source_file(source, name):
    """The path of output file ``name``'s source in ``source`` (either layout)."""
    for relative in FILES[name]:
        path = source / relative
        if path.is_file():
            return path
    raise SystemExit(f'{source}: neither {" nor ".join(FILES[name])} found')


def trim_distribution(text):
    """The released packages of a distribution.yaml's text, as a dict (see the docstring)."""
    data = yaml.safe_load(text)
    repositories = {}
    for name, repository in data['repositories'].items():
        release = repository.get('release') or {}
        if 'version' not in release:
            continue
        kept = {'version': release['version']}
        if 'packages' in release:
            kept['packages'] = list(release['packages'])
        repositories[name] = {'release': kept}
    return {'release_platforms': data['release_platforms'], 'repositories': repositories}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('source', nargs='?', type=pathlib.Path, default=DEFAULT_SOURCE)
    args = parser.parse_args(argv)
    OUTPUT.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        path = source_file(args.source, name)
        raw = path.read_bytes()
        print(f'{name}: from {path}, sha256 {hashlib.sha256(raw).hexdigest()}')
        if name != 'jazzy_distribution.yaml':
            (OUTPUT / name).write_bytes(raw)
            continue
        trimmed = trim_distribution(raw.decode())
        header = ('# Trimmed by tools/trim_rosdistro.py from rosdistro jazzy/distribution.yaml\n'
                  f'# (sha256 {hashlib.sha256(raw).hexdigest()}):\n'
                  '# release_platforms and the release version and packages of each released\n'
                  '# repository.\n')
        (OUTPUT / name).write_text(header + yaml.safe_dump(trimmed, sort_keys=True))
        count = sum(len(r['release'].get('packages', [r])) for r in
                    trimmed['repositories'].values())
        print(f'  {len(trimmed["repositories"])} released repositories, {count} packages')
    return 0


if __name__ == '__main__':
    sys.exit(main())
