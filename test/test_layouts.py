"""The RViz and Foxglove layouts name only what the node has.

``config/bicycle_sim.rviz`` (RViz2) and ``config/bicycle_sim.foxglove.json`` (a Foxglove app
layout, "Import from file") are written by hand, so nothing but this test keeps them in step
with the node.  A layout that names a renamed topic or frame shows nothing and says little
about why, so every name is checked against the node itself:

* topics against the topic table (:data:`bicycle_sim.interface.topics.TOPICS`) resolved in the
  namespace, with the message type where the layout implies one (an RViz display class, a
  Foxglove Publish panel's datatype, the URDF source) and QoS an RViz subscription can match
  (a latched topic needs Transient Local, or the message published before RViz started is
  lost);
* frames against the frame ids of the messages the node publishes (``BicycleMessages``:
  /tf, /tf_static and the headers), including the URDF links that RobotModel and the Foxglove
  URDF layer look up with their TF prefix;
* Foxglove message paths field by field against the rosidl message classes
  (``get_fields_and_field_types()``), down to a number; an index into ``state`` or
  ``joint_states`` must be the index of the joint its series label names, in the names the
  node publishes (so a reordering of the state names fails here);
* the namespaced variant: the sed command documented in the .rviz header (and the one for the
  Foxglove layout, which is JSON and cannot carry a comment) applied to the files gives names
  that exist for a node in namespace /bike1 with frame_prefix bike1/.

The checkers return lists of problems; ``test_the_checks_fail_on_renames`` shows that they
find a renamed topic, frame, field and a moved index.  Headless RViz and the Foxglove app are
not run here: the file formats follow rviz's own default.rviz and display sources (Jazzy) and
the Foxglove layout and panel configs of the app (exported layouts, foxglove-sdk's
``foxglove.layouts`` key names).
"""

import functools
import json
from pathlib import Path
import re
import shlex
import shutil
import subprocess
from typing import NamedTuple
import xml.etree.ElementTree as ElementTree

import pytest
import yaml

from bicycle_sim.interface import settings, topics

REPO = Path(__file__).resolve().parents[1]
RVIZ = REPO / 'config' / 'bicycle_sim.rviz'
FOXGLOVE = REPO / 'config' / 'bicycle_sim.foxglove.json'
README = REPO / 'README.md'
#: The namespace and frame prefix of the documented namespaced variant (README's bike1).
NAMESPACE, PREFIX = '/bike1', 'bike1/'
#: The sed expressions that turn the Foxglove layout into that of /bike1 with prefix bike1/:
#: every topic (a string starting with '/'), the display, fixed and grid frames, and the URDF
#: layer's frame prefix.  README's command must use these (test_readme_commands_are_tested).
FOXGLOVE_SED = (r's#"/([a-z])#"/bike1/\1#g',
                r's#"(followTf|fixedFrame|frameId)": "#"\1": "bike1/#',
                r's#"framePrefix": ""#"framePrefix": "bike1/"#')

#: RViz display classes that subscribe to a topic, and the message type they take.
RVIZ_TOPIC_TYPES = {'rviz_default_plugins/RobotModel': 'std_msgs/msg/String',
                    'rviz_default_plugins/MarkerArray': 'visualization_msgs/msg/MarkerArray',
                    'rviz_default_plugins/Odometry': 'nav_msgs/msg/Odometry'}
#: RViz display classes that name no topic.
RVIZ_NO_TOPIC = {'rviz_default_plugins/Grid', 'rviz_default_plugins/TF',
                 'rviz_default_plugins/Axes'}
#: RViz's QoS words (rviz_common qos_profile_property.cpp) in the topic table's words.
RVIZ_QOS = {'Reliable': 'reliable', 'Best Effort': 'best_effort',
            'Transient Local': 'transient_local', 'Volatile': 'volatile'}
FIXED_FRAME = '<Fixed Frame>'
FOXGLOVE_FOLLOW_MODES = {'follow-pose', 'follow-heading', 'follow-position', 'follow-none'}
NUMBERS = {'double', 'float', 'int8', 'uint8', 'int16', 'uint16', 'int32', 'uint32', 'int64',
           'uint64', 'float32', 'float64', 'byte', 'octet'}
_FIELD = re.compile(r'(?P<name>[A-Za-z_][A-Za-z0-9_]*)(\[(?P<index>\d+)\])?')
_MESSAGE_PATH = re.compile(r'(?P<topic>/[A-Za-z0-9_/]*[A-Za-z0-9_])\.(?P<fields>.+)')
_ARRAY = re.compile(r'sequence<(?P<sequence>[^,>]+)(, \d+)?>|(?P<array>[^\[]+)\[(?P<n>\d+)\]')


class NodeView(NamedTuple):
    """What the node publishes that a layout can name."""

    frames: frozenset     # every frame id of /tf, /tf_static and the state topics' headers
    links: tuple          # the link names of robot_description (the URDF)
    names: dict           # JointState topic (table name) -> the names it publishes, in order


@functools.cache
def _node_view(prefix):
    from rclpy.serialization import deserialize_message

    from bicycle_sim.dynamics.simulator import Simulator
    from bicycle_sim.ros.messages import BicycleMessages, message_class, Snapshot

    defaults = settings.defaults()
    sim = Simulator()
    messages = BicycleMessages(sim, defaults['frame_id'], defaults['base_frame_id'], prefix)
    published = {name: deserialize_message(data, message_class(topics.topic(name).type))
                 for name, data in messages.update(Snapshot(sim, 0)).items()}
    published.update(messages.static(0))
    frames = {frame for name in ('/tf', '/tf_static') for tf in published[name].transforms
              for frame in (tf.header.frame_id, tf.child_frame_id)}
    frames |= {published['odom'].header.frame_id, published['odom'].child_frame_id,
               published['pose'].header.frame_id}
    frames |= {marker.header.frame_id for marker in published['markers'].markers}
    urdf = ElementTree.fromstring(published['robot_description'].data)
    links = tuple(link.get('name') for link in urdf.iter('link'))
    names = {name: tuple(published[name].name) for name in ('state', 'joint_states')}
    return NodeView(frozenset(frames), links, names)


def node_view(prefix=''):
    """The :class:`NodeView` of a node with ``frame_prefix`` prefix and default frame ids."""
    pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')
    return _node_view(prefix)


def table_topic(name, namespace, specs):
    """The topic table entry whose name, resolved in ``namespace``, is ``name`` (or None)."""
    return next((spec for spec in specs if topics.absolute(spec.name, namespace) == name), None)


def message_fields(msgtype):
    """{field: type} of a message type ('pkg/msg/Type' or 'pkg/Type'), from its rosidl class."""
    from bicycle_sim.ros.messages import message_class

    pkg, *_, name = msgtype.split('/')
    return message_class(f'{pkg}/msg/{name}').get_fields_and_field_types()


def field_type(msgtype, path):
    """The rosidl type of the field at ``path`` ('twist.twist.linear.x', 'position[3]') of
    ``msgtype``; ValueError says which part does not exist."""
    kind = msgtype
    for part in path.split('.'):
        match = _FIELD.fullmatch(part)
        if match is None:
            raise ValueError(f'{part!r} is not a field name with an optional [index]')
        if '/' not in kind:
            raise ValueError(f'{kind} has no fields (asked for {part!r})')
        fields = message_fields(kind)
        if match['name'] not in fields:
            raise ValueError(f'{kind} has no field {match["name"]!r} (it has {", ".join(fields)})')
        kind = fields[match['name']]
        if match['index'] is not None:
            array = _ARRAY.fullmatch(kind)
            if array is None:
                raise ValueError(f'{match["name"]} ({kind}) is not an array')
            if array['array'] and int(match['index']) >= int(array['n']):
                raise ValueError(f'{match["name"]} ({kind}) has no element {match["index"]}')
            kind = array['sequence'] or array['array']
    return kind


# ------------------------------------------------------------------------------------------
# RViz

def load_rviz(text=None):
    """The .rviz file (or ``text``) as YAML, which is what RViz reads (yaml-cpp)."""
    return yaml.safe_load(RVIZ.read_text() if text is None else text)


def rviz_problems(config, namespace, node, specs=topics.TOPICS):
    """Every topic, QoS and frame of an RViz config that the node (in ``namespace``, with the
    frames of ``node``) does not have, as readable lines."""
    problems, frames = [], []
    manager = config['Visualization Manager']
    frames.append(('Global Options', manager['Global Options']['Fixed Frame']))
    for display in manager['Displays']:
        kind, name = display['Class'], display['Name']
        if kind in RVIZ_TOPIC_TYPES:
            key = 'Description Topic' if kind.endswith('/RobotModel') else 'Topic'
            problems += _rviz_topic(name, kind, display[key], namespace, specs)
        elif kind not in RVIZ_NO_TOPIC:
            problems.append(f'{name}: display class {kind} is unknown to this test')
        if display.get('Reference Frame', FIXED_FRAME) != FIXED_FRAME:
            frames.append((name, display['Reference Frame']))
        if kind.endswith('/RobotModel'):
            prefix = display['TF Prefix']    # rviz's TFLinkUpdater: prefix + '/' + link
            frames += [(f'{name} link {link}', f'{prefix}/{link}' if prefix else link)
                       for link in node.links]
    for tool in manager.get('Tools') or ():
        if 'Topic' in tool:
            problems.append(f'tool {tool["Class"]} publishes on {tool["Topic"]}: no node topic')
    view = manager['Views']['Current']
    if view.get('Target Frame', FIXED_FRAME) != FIXED_FRAME:
        frames.append(('Views', view['Target Frame']))
    problems += [f'{where}: frame {frame!r} is not published (the node has '
                 f'{", ".join(sorted(node.frames))})'
                 for where, frame in frames if frame not in node.frames]
    return problems


def _rviz_topic(name, kind, topic, namespace, specs):
    spec = table_topic(topic['Value'], namespace, specs)
    if spec is None:
        return [f'{name}: {topic["Value"]} is not a topic of the node in namespace '
                f'{namespace or "/"}']
    problems = []
    if spec.direction != 'published' or spec.type != RVIZ_TOPIC_TYPES[kind]:
        problems.append(f'{name}: {kind} takes {RVIZ_TOPIC_TYPES[kind]}, the node '
                        f'{spec.direction} {spec.type} on {spec.name}')
    reliability = RVIZ_QOS.get(topic.get('Reliability Policy'))
    durability = RVIZ_QOS.get(topic.get('Durability Policy'))
    if reliability is None or durability is None:
        problems.append(f'{name}: give {topic["Value"]} an explicit reliability and '
                        f'durability policy, not {topic}')
    elif (reliability == 'reliable' and spec.qos.reliability != 'reliable'
          or durability == 'transient_local' and not spec.latched):
        problems.append(f'{name}: {reliability}/{durability} does not match the offered '
                        f'{spec.qos.reliability}/{spec.qos.durability}')
    elif spec.latched and durability != 'transient_local':
        problems.append(f'{name}: {spec.name} is latched: a {durability} subscription misses '
                        'the message published before it')
    return problems


def rviz_namespace_command():
    """The sed command of the .rviz header, as argv reading the file (its output: stdout)."""
    lines = [line.lstrip('#').strip() for line in RVIZ.read_text().splitlines()
             if line.startswith('#') and line.lstrip('#').strip().startswith('sed ')]
    assert len(lines) == 1, f'one sed command in the header of {RVIZ.name}, found {lines}'
    argv = shlex.split(lines[0])
    argv = argv[:argv.index('>')]
    assert argv[-1] == RVIZ.name, argv
    return argv[:-1] + [str(RVIZ)]


def sed(argv):
    """Run a sed command (argv); its output."""
    if shutil.which('sed') is None:
        pytest.skip('no sed here')
    return subprocess.run(argv, capture_output=True, text=True, check=True).stdout


# ------------------------------------------------------------------------------------------
# Foxglove

def load_foxglove(text=None):
    """The Foxglove layout (or ``text``) as JSON."""
    return json.loads(FOXGLOVE.read_text() if text is None else text)


def layout_leaves(node):
    """The panel ids of a layout tree (a panel id, or a split with first/second)."""
    if isinstance(node, str):
        return [node]
    assert node['direction'] in ('row', 'column'), node
    assert 0 < node.get('splitPercentage', 50) < 100, node
    return layout_leaves(node['first']) + layout_leaves(node['second'])


def foxglove_problems(layout, namespace, node, specs=topics.TOPICS):
    """Every topic, frame and message path of a Foxglove layout that the node (in
    ``namespace``, with the frames of ``node``) does not have."""
    problems = []
    for panel_id, config in layout['configById'].items():
        kind = panel_id.split('!')[0]
        check = {'3D': _three_d, 'Plot': _plot, 'Publish': _publish}.get(kind)
        if check is None:
            problems.append(f'{panel_id}: panel type {kind} is unknown to this test')
        else:
            problems += [f'{panel_id}: {text}' for text in check(config, namespace, node, specs)]
    return problems


def _published(name, namespace, specs):
    spec = table_topic(name, namespace, specs)
    return spec if spec is not None and spec.direction == 'published' else None


def _three_d(config, namespace, node, specs):
    problems = []
    if config.get('followMode') not in FOXGLOVE_FOLLOW_MODES:
        problems.append(f'follow mode {config.get("followMode")!r}')
    frames = [('display frame', config['followTf']), ('fixed frame', config.get('fixedFrame'))]
    for topic in config.get('topics', {}):
        if _published(topic, namespace, specs) is None:
            problems.append(f'{topic} is not a topic the node publishes in {namespace or "/"}')
    for layer_id, layer in config.get('layers', {}).items():
        frames.append((f'layer {layer_id}', layer.get('frameId')))
        if layer['layerId'] != 'foxglove.Urdf':
            continue
        spec = _published(layer.get('topic'), namespace, specs)
        if layer.get('sourceType') != 'topic' or spec is None:
            problems.append(f'URDF layer {layer_id}: no topic of the node ({layer})')
        elif spec.type != 'std_msgs/msg/String':
            problems.append(f'URDF layer {layer_id}: {spec.name} is {spec.type}')
        frames += [(f'URDF layer {layer_id} link {link}', layer.get('framePrefix', '') + link)
                   for link in node.links]
    problems += [f'{where}: frame {frame!r} is not published' for where, frame in frames
                 if frame is not None and frame not in node.frames]
    return problems


def _plot(config, namespace, node, specs):
    problems = []
    for series in config['paths']:
        path, label = series['value'], series.get('label', '')
        match = _MESSAGE_PATH.fullmatch(path)
        spec = match and table_topic(match['topic'], namespace, specs)
        if spec is None:
            problems.append(f'{path}: not a topic of the node in {namespace or "/"}')
            continue
        try:
            leaf = field_type(spec.type, match['fields'])
        except ValueError as exc:
            problems.append(f'{path}: {exc}')
            continue
        if leaf not in NUMBERS:
            problems.append(f'{path}: {leaf} is not a number')
        indexed = _FIELD.fullmatch(match['fields'])
        if spec.type == 'sensor_msgs/msg/JointState' and indexed and indexed['index']:
            names, index = node.names.get(spec.name, ()), int(indexed['index'])
            if index >= len(names):
                problems.append(f'{path}: {spec.name} publishes {len(names)} names {names}')
            elif not label.startswith(names[index] + ' '):
                problems.append(f'{path}: entry {index} of {spec.name} is {names[index]!r}, '
                                f'the label says {label!r}')
    return problems


def _publish(config, namespace, node, specs):
    spec = table_topic(config['topicName'], namespace, specs)
    if spec is None or spec.direction != 'subscribed':
        return [f'{config["topicName"]} is not a topic the node subscribes to']
    if config['datatype'] != spec.type:
        return [f'{spec.name} takes {spec.type}, not {config["datatype"]}']
    fields = message_fields(spec.type)
    value = json.loads(config['value'])
    return [f'{spec.type} has no numeric field {key!r}' for key in value
            if fields.get(key) not in NUMBERS]


# ------------------------------------------------------------------------------------------
# the tests

def test_rviz_config_has_the_structure_rviz_reads():
    """The .rviz parses as YAML with the keys RViz's VisualizationFrame and
    VisualizationManager load: panels (rviz_common), displays with class, name, enabled and
    value, the fixed frame, a view; and a dock layout that names every panel (restoreState
    matches docks by name: a panel it does not name opens as a floating window)."""
    config = load_rviz()
    assert set(config) == {'Panels', 'Visualization Manager', 'Window Geometry'}
    panels = config['Panels']
    assert all(panel['Class'].startswith('rviz_common/') and panel['Name'] for panel in panels)
    manager = config['Visualization Manager']
    assert manager['Class'] == '' and manager['Name'] == 'root' and manager['Enabled'] is True
    assert isinstance(manager['Global Options']['Fixed Frame'], str)
    for display in manager['Displays']:
        assert display['Class'].startswith('rviz_default_plugins/'), display
        assert {'Name', 'Enabled', 'Value'} <= set(display), display
        assert display['Enabled'] == display['Value'], display
    assert [d['Name'] for d in manager['Displays']] == \
        list(dict.fromkeys(d['Name'] for d in manager['Displays']))   # unique names
    assert manager['Views']['Current']['Class'].startswith('rviz_default_plugins/')
    state = bytes.fromhex(config['Window Geometry']['QMainWindow State'])
    for panel in panels:
        assert panel['Name'].encode('utf-16-be') in state, panel['Name']
    robot = next(d for d in manager['Displays'] if d['Class'].endswith('/RobotModel'))
    assert robot['Description Source'] == 'Topic'


def test_rviz_config_names_only_what_the_node_publishes():
    """Every topic (with type and QoS) and frame of the .rviz exists for the node with the
    default settings (root namespace, no frame prefix)."""
    assert rviz_problems(load_rviz(), '', node_view()) == []


def test_rviz_namespace_command_gives_names_of_a_namespaced_node():
    """The sed command of the .rviz header turns it into the config of a node in /bike1 with
    frame_prefix bike1/; the file as it is names nothing of that node."""
    namespaced = load_rviz(sed(rviz_namespace_command()))
    assert rviz_problems(namespaced, NAMESPACE, node_view(PREFIX)) == []
    assert rviz_problems(load_rviz(), NAMESPACE, node_view(PREFIX)) != []


def test_foxglove_layout_has_the_structure_of_an_exported_layout():
    """The layout parses as JSON with the keys of a layout the app exports (configById, the
    panel tree, variables, user scripts, playback) and a tree whose panels are exactly those
    configured (a panel id is its type, '!', a unique suffix)."""
    layout = load_foxglove()
    assert set(layout) == {'configById', 'layout', 'globalVariables', 'userNodes',
                           'playbackConfig'}
    leaves = layout_leaves(layout['layout'])
    assert sorted(leaves) == sorted(layout['configById'])
    assert all(re.fullmatch(r'[A-Za-z0-9]+![A-Za-z0-9]+', panel) for panel in leaves), leaves
    for panel_id, config in layout['configById'].items():
        if panel_id.startswith('Plot!'):
            assert config['paths'] and all(
                {'value', 'enabled', 'timestampMethod', 'label'} <= set(series)
                for series in config['paths']), panel_id


def test_foxglove_layout_names_only_what_the_node_has():
    """Every topic, frame and message path of the Foxglove layout exists for the node with the
    default settings; roll, steer and the efforts are read at the index of their names."""
    assert foxglove_problems(load_foxglove(), '', node_view()) == []


def test_foxglove_namespace_command_gives_names_of_a_namespaced_node():
    """The documented sed command (FOXGLOVE_SED) turns the layout into that of a node in /bike1
    with frame_prefix bike1/; the layout as it is names nothing of that node."""
    argv = ['sed', '-E'] + [arg for expression in FOXGLOVE_SED for arg in ('-e', expression)]
    namespaced = load_foxglove(sed(argv + [str(FOXGLOVE)]))
    assert foxglove_problems(namespaced, NAMESPACE, node_view(PREFIX)) == []
    assert len(foxglove_problems(load_foxglove(), NAMESPACE, node_view(PREFIX))) > 5


def test_readme_commands_are_tested():
    """Where README.md gives the namespace commands of the layouts, they are the tested ones
    (the .rviz header's expressions and FOXGLOVE_SED)."""
    text = README.read_text()
    if 'bicycle_sim.foxglove.json' not in text:
        pytest.skip('README.md does not describe the layouts yet')
    rviz = rviz_namespace_command()
    expressions = [rviz[i + 1] for i, arg in enumerate(rviz) if arg == '-e'] + list(FOXGLOVE_SED)
    missing = [e for e in expressions if f"-e '{e}'" not in text]
    assert missing == [], 'README.md lacks these sed expressions of the layouts'


def test_the_checks_fail_on_renames():
    """The checkers are not vacuous: a renamed topic in the table, another frame prefix, a
    message path to a field that does not exist, an index that moved and a latched topic
    subscribed volatile are all reported."""
    rviz, layout, node = load_rviz(), load_foxglove(), node_view()
    volatile = load_rviz(RVIZ.read_text().replace('Transient Local', 'Volatile'))
    assert any('robot_description is latched' in p for p in rviz_problems(volatile, '', node))
    renamed = tuple(spec._replace(name='odometry') if spec.name == 'odom' else spec
                    for spec in topics.TOPICS)
    assert any('/odom' in p for p in rviz_problems(rviz, '', node, renamed))
    assert any('/odom' in p for p in foxglove_problems(layout, '', node, renamed))
    other = node_view('bike2/')
    assert any("'odom'" in p for p in rviz_problems(rviz, '', other))
    assert any("'base_link'" in p for p in foxglove_problems(layout, '', other))
    assert any("'odom'" in p for p in foxglove_problems(layout, '', other))
    text = FOXGLOVE.read_text()
    for good, bad, says in (('/state.position[3]', '/state.position[4]', "is 'pitch'"),
                            ('/steer_torque.data', '/steer_torque.value', "no field 'value'"),
                            ('/odom.twist.twist.linear.x', '/odom.twist.linear.x',
                             "no field 'linear'")):
        assert good in text
        problems = foxglove_problems(load_foxglove(text.replace(good, bad)), '', node)
        assert any(says in p for p in problems), (bad, problems)
