"""Draw what a TF + robot-description viewer shows of a recording (the README's figure).

``python docs/tf_figure.py RUN.mcap OUT.png [--times 0,1,2,...]`` (or OUT.pdf, OUT.svg):
composes the recorded /tf and /tf_static transforms (nothing from the simulator) into each
link's pose in the fixed frame and draws the links' URDF visuals (read from the recorded
``robot_description`` with yourdfpy, an independent URDF library) at the given times, with the
``base_link`` axes and the path of the rear axle: the picture RViz's RobotModel and TF displays
or Foxglove's 3D panel draw from the same bag.
"""

import argparse
import io
import sys

import mpl_toolkits.mplot3d  # noqa: F401 (the 3d projection)
import numpy as np
import yourdfpy

from bicycle_sim.dynamics import plotting
from bicycle_sim.interface import conventions as rc
from bicycle_sim.recording import read_mcap


def _matrix(transform):
    t, r = transform.transform.translation, transform.transform.rotation
    T = np.eye(4)
    T[:3, :3] = rc.rotation_from_quaternion([r.x, r.y, r.z, r.w])
    T[:3, 3] = [t.x, t.y, t.z]
    return T


def _poses(tree, root):
    """{frame: 4x4 pose in root} of a {child: (parent, 4x4)} tree."""
    poses = {root: np.eye(4)}

    def pose(frame):
        if frame not in poses:
            parent, local = tree[frame]
            poses[frame] = pose(parent) @ local
        return poses[frame]
    for frame in tree:
        pose(frame)
    return poses


def _visual_lines(robot):
    """{link: [(N, 3) polyline in the link frame]}: cylinders as rims, spheres as rings."""
    lines = {}
    circle = np.linspace(0.0, 2.0 * np.pi, 61)
    for name, link in robot.link_map.items():
        for visual in link.visuals:
            origin = visual.origin if visual.origin is not None else np.eye(4)
            geometry = visual.geometry
            if geometry.cylinder is not None:
                r, length = geometry.cylinder.radius, geometry.cylinder.length
                if r > 0.1:   # a wheel: its rim
                    pts = np.stack([r * np.cos(circle), r * np.sin(circle),
                                    np.zeros_like(circle)], 1)
                else:         # a tube: its axis
                    pts = np.array([[0.0, 0.0, -length / 2], [0.0, 0.0, length / 2]])
            elif geometry.box is not None:
                pts = np.array([[-geometry.box.size[0] / 2, 0.0, 0.0],
                                [geometry.box.size[0] / 2, 0.0, 0.0]])
            else:
                continue
            pts = (origin[:3, :3] @ pts.T).T + origin[:3, 3]
            lines.setdefault(name, []).append(pts)
    return lines


COLOURS = {'rear_wheel': '0.15', 'front_wheel': '0.15', 'base_link': 'tab:red',
           'front_frame': 'tab:blue', 'rear_frame_mass_centre': 'tab:red',
           'front_frame_mass_centre': 'tab:blue'}


def _draw(ax, poses, lines, axes, length):
    """The links' visuals at their poses; the axes of the frames in ``axes`` ('base': the
    first child of the fixed frame)."""
    for frame, pose in poses.items():
        link = frame.split('/')[-1]
        for pts in lines.get(link, []):
            world = (pose[:3, :3] @ pts.T).T + pose[:3, 3]
            ax.plot(world[:, 0], world[:, 1], world[:, 2], color=COLOURS.get(link, 'k'),
                    lw=1.2)
        if frame in axes or (axes == ('base',) and link == 'base_link'):
            for axis, colour in zip(range(3), ('r', 'g', 'b')):
                end = pose[:3, 3] + length * pose[:3, axis]
                ax.plot(*zip(pose[:3, 3], end), color=colour, lw=1.5)


def _limits(ax, points, margin):
    """Equal scales on the three axes around points (z from the ground)."""
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    lo[2] = 0.0
    span = hi - lo
    for setter, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo, hi):
        setter(a, b)
    ax.set_box_aspect(span)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('run')
    parser.add_argument('output')
    parser.add_argument('--times', default='0,1.5,3,4.5,6,7',
                        help='seconds, comma separated (0,1.5,3,4.5,6,7: the README figure)')
    args = parser.parse_args(argv)
    contents = read_mcap(args.run)
    by_topic = {}
    for m in contents.messages:
        by_topic.setdefault(m.topic.rsplit('/', 1)[-1] if m.topic.startswith('/tf')
                            else m.topic, []).append(m)
    description = next(m for t, ms in by_topic.items() if t.endswith('robot_description')
                       for m in ms).message.data
    robot = yourdfpy.URDF.load(io.BytesIO(description.encode()), load_meshes=False)
    lines = _visual_lines(robot)
    static = {tr.child_frame_id: (tr.header.frame_id, _matrix(tr))
              for m in by_topic['tf_static'] for tr in m.message.transforms}
    tf = by_topic['tf']
    root = tf[0].message.transforms[0].header.frame_id
    path = np.array([_matrix(m.message.transforms[0])[:3, 3] for m in tf])

    with plotting.style():
        return _figure(args, tf, static, lines, root, path)


def _figure(args, tf, static, lines, root, path):
    """Draw and write the figure (inside the plotting style)."""
    times = [float(t) for t in args.times.split(',')]
    fig = plotting.figure(12, 5.5, layout=None)
    close = fig.add_subplot(1, 2, 1, projection='3d')
    wide = fig.add_subplot(1, 2, 2, projection='3d')
    wide.plot(path[:, 0], path[:, 1], 0 * path[:, 2], color='0.6', lw=1,
              label='rear axle path (projected on the ground)')
    t0 = tf[0].log_time
    for t in times:
        m = min(tf, key=lambda m: abs((m.log_time - t0) * 1e-9 - t))
        tree = dict(static)
        tree.update({tr.child_frame_id: (tr.header.frame_id, _matrix(tr))
                     for tr in m.message.transforms})
        poses = _poses(tree, root)
        _draw(wide, poses, lines, axes=('base',), length=0.5)
        base = poses[tf[0].message.transforms[0].child_frame_id]
        wide.text(base[0, 3], base[1, 3], base[2, 3] + 1.0, f'{t:g} s', fontsize=8)
        if t == times[len(times) // 2]:
            _draw(close, poses, lines, axes=tuple(poses), length=0.15)
            _limits(close, np.array([p[:3, 3] for f, p in poses.items() if f != root]),
                    margin=0.3)
            close.set_title(f'every TF frame at t = {t:g} s (x red, y green, z blue)',
                            fontsize=9)
    lo, hi = path.min(axis=0), path.max(axis=0)
    _limits(wide, np.array([lo, hi, [lo[0], lo[1], 4.0]]), margin=1.0)
    wide.set_title(f'{args.run.rsplit("/", 1)[-1]}: the URDF posed by the recorded /tf',
                   fontsize=9)
    wide.legend(loc='upper left', fontsize=8)
    for ax in (close, wide):
        ax.set_xlabel(f'x [m] ({root})')
        ax.set_ylabel('y [m]')
        ax.set_zlabel('z [m]')
    close.view_init(elev=15, azim=-125)
    wide.view_init(elev=35, azim=-70)
    plotting.save(fig, args.output)
    return 0


if __name__ == '__main__':
    sys.exit(main())
