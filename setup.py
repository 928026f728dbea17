"""ament_python package definition of bicycle_sim."""

from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

package_name = 'bicycle_sim'
REQUIREMENTS = Path(__file__).resolve().parent / 'requirements'
#: The optional groups: requirements/<group>.txt, each on top of requirements/runtime.txt.
GROUPS = ('foxglove', 'sweep', 'gym', 'bench', 'dev')


def requirements(group):
    """The pinned requirements of requirements/<group>.txt, with the files it includes (-r)."""
    out = []
    for line in (REQUIREMENTS / f'{group}.txt').read_text().splitlines():
        line = line.split('#', 1)[0].strip()
        if line.startswith('-r '):
            out += [r for r in requirements(Path(line[3:].strip()).stem) if r not in out]
        elif line and line not in out:
            out.append(line)
    return out


RUNTIME = requirements('runtime')

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'benchmarks']),
    package_data={package_name + '.dynamics': ['*.c'],
                  package_name + '.recording': ['view_page/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config',
         glob('config/*.yaml') + glob('config/*.rviz') + glob('config/*.json')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config/bicycles', glob('config/bicycles/*.yaml')),
        ('share/' + package_name + '/config/sweeps', glob('config/sweeps/*.yaml')),
    ],
    # The pins of requirements/ (the files are the single source; make setup installs them
    # with pip -r and this package with --no-deps).
    install_requires=RUNTIME,
    zip_safe=False,
    maintainer='bicycle_sim developers',
    maintainer_email='bicycle_sim@example.org',
    description='Real-time Carvallo-Whipple bicycle simulator for ROS 2',
    license='BSD-3-Clause',
    # colcon test runs pytest for packages that name it here (tests_require is gone from
    # setuptools; ROS 2 Jazzy's ament_python packages declare the 'test' extra).
    extras_require={'test': ['pytest'],
                    **{group: [r for r in requirements(group) if r not in RUNTIME]
                       for group in GROUPS}},
    entry_points={
        'console_scripts': [
            'bicycle_sim = bicycle_sim.cli:main',
            'bicycle_sim_node = bicycle_sim.ros.node:main',
            'balance_controller = bicycle_sim.ros.controller_node:main',
            'resume_when_controlled = bicycle_sim.ros.starter:main',
        ],
        # Gymnasium's plugin group (loaded by Gymnasium 0.26-0.29; 1.x registers on import of
        # bicycle_sim.envs): the name is the namespace, the function registers the envs.
        'gymnasium.envs': [
            'bicycle_sim = bicycle_sim.envs:register_envs',
        ],
    },
)
