"""The vendored ROS interface packages (interfaces/, built by tools/build_interfaces.py).

tf2_msgs and simulation_interfaces have no PyPI wheels; ``make setup`` generates them into the
venv.  These tests check that they import and work with rclpy (serialization, a /tf publisher and
subscriber), that their RIHS01 type hashes (REP-2011), computed here independently from the
installed type descriptions, equal those of real builds, and that the vendored definition files
are the upstream texts.

Reference type hashes (``REFERENCE_HASHES``) were read from rosidl_generator_c output committed
to public repositories (stored copies, found by content):

* tf2_msgs/msg/TFMessage: ``tf2_msgs__msg__TFMessage__EXPECTED_HASH`` in the generated
  ``*__description.c`` of two third-party packages that nest a TFMessage
  (my_mesh_interfaces/msg/MeshTf and object_search_msgs/msg/ObjectMaskWithTf), built against
  Jazzy's geometry_msgs (their TransformStamped hash is the one in this venv's geometry_msgs).
* simulation_interfaces: the ``get_type_hash`` functions and ``EXPECTED_HASH`` tables of a
  committed build of simulation_interfaces (``simulation_interfaces/*/detail/*__description.c``;
  the same files embed the raw .msg/.srv sources that the vendored files were checked against).

The vendored simulation_interfaces is the Jazzy release as listed in ros/rosdistro's
jazzy/distribution.yaml (1.2.0-1; the 2.x line is Rolling's).
"""

import hashlib
import json
from pathlib import Path
import sys
import time

import pytest

REPO = Path(__file__).resolve().parents[1]
INTERFACES = REPO / 'interfaces'
SHARE = Path(sys.prefix) / 'share'

# -- provenance of the vendored definition files (stored public sources, read 2026) -----------
SIM_RELEASE = 'ros2-gbp/simulation_interfaces-release'  # the bloom release repository
SIM_1_0_0 = 'cc7ea5e18d2bbc0e397f0e5ba3e4f6ab9db85a2b'   # its import of 1.0.0 (unchanged since)
BUILD_RAW_SOURCE = 'toplevel_type_raw_source of a committed simulation_interfaces build'
ROS1_GEOMETRY2 = ('ros/geometry2 tf2_msgs/msg/TF2Error.msg '
                  '(ROS 1 md5 bc6848fd6fd750c92e38575618a4917d)')
NOT_STORED = 'upstream file not in the stored sources'
RCL_INTERFACES = ('ros2/rcl_interfaces', 'Jazzy 2.0.2, commit 003987e (the copy beside the ROS 2 '
                  'command-line sources used by the tests; launch_ros imports it)')

#: vendored file -> ((source, where), sha256 of the upstream text).  The ros2/geometry2 copies in
#: the stored sources are from 2019 (TF2Error there still says NO_ERRORS); Jazzy's constants
#: (NO_ERROR ... TRANSFORM_ERROR) agree with rosbags' ros2_jazzy typestore.  Constants and
#: comments do not enter the type hash; the fields are checked by the hash tests below.
UPSTREAM = {
    'composition_interfaces/srv/ListNodes.srv': (
        RCL_INTERFACES, '7b01c631b25d12e91315098748bb526f19101c70041613704ac8f09b7482db63'),
    'composition_interfaces/srv/LoadNode.srv': (
        RCL_INTERFACES, 'db83f2776f37bf2cbe94ba8d3e8fefb0bca5b3edaa978e2b151c16f41bb47f11'),
    'composition_interfaces/srv/UnloadNode.srv': (
        RCL_INTERFACES, '6b6106bb2ba8ec9c8fd3812ab57a57775da388d12754bc6b266e1a883618f4d9'),
    'tf2_msgs/msg/TFMessage.msg': (
        (NOT_STORED, 'field line fixed by the TFMessage type hash'),
        'f3fca610a59b31ee4c7b740522ecdd0fd8c76002170088111409e4df513f1dfc'),
    'tf2_msgs/msg/TF2Error.msg': (
        (ROS1_GEOMETRY2, 'ROS 1 text, NO_ERROR..TRANSFORM_ERROR'),
        'f1f3603b877ed51a5a28b264257e9bc37312e32a767838f52310d07027d819ab'),
    'tf2_msgs/srv/FrameGraph.srv': (
        (NOT_STORED, 'as quoted by third-party stored sources'),
        '2e2cb255db16243bbedf930cb5e1f192829a43f37b7786a882424c364b37152b'),
    'tf2_msgs/action/LookupTransform.action': (
        ('ros2/geometry2', '25126cc8f66d5937489424034e82db978778cac7'),
        'f82a4583b425d75d443d14688eb5fc6be5e86ced6d6017d13f1e18c1aae1315c'),
    'simulation_interfaces/msg/Bounds.msg': (
        (BUILD_RAW_SOURCE, 'index id 66840549843'),
        'a3d0be36cee7519c6b8bcbbdf521485936d8fcf2d8a1c4303ec5c91b36afbdfb'),
    'simulation_interfaces/msg/EntityCategory.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        '4a2ee319fd4c6434b96a609354403fc5c8d6ddd4867caa68964494a1a8fac20f'),
    'simulation_interfaces/msg/EntityFilters.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        '82def8ec62e6d67a259be3206aa1ff91184b02492bab29cf64977fcae41f2d74'),
    'simulation_interfaces/msg/EntityInfo.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        'a62a334a965baec0243eef05087173039ec8720cb18146794596daea750448d8'),
    'simulation_interfaces/msg/EntityState.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        'eae90d9b39d6e677cb4e164830fa06dfe0b2024dc19197517bcb284d37da7c93'),
    'simulation_interfaces/msg/NamedPose.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        '026cdd30cd375d71c0fc6d863354473a37e56923ce6efd1174db5cf59e389b3f'),
    'simulation_interfaces/msg/Resource.msg': (
        (SIM_RELEASE, '4a388cf1d16545a1fa49cbf1854e76f88b733433'),
        'c8c09233de7fbfaac2bd40b977908bfe8dfc37f834425c56d536b38f2e5d3d2b'),
    'simulation_interfaces/msg/Result.msg': (
        (BUILD_RAW_SOURCE, 'index id 67053453257'),
        '85535938fe4f17382c0870030f8959d72001b7d6b90c429f2987d40247f3f4f5'),
    'simulation_interfaces/msg/SimulationState.msg': (
        (SIM_RELEASE, '358396fdae8b7f1424f28449a6b4ff44a37917db'),
        '31624be4a8b6af6888cbaca0b9a0800aaa9b3678b6429e99aadcd18627c4e5d3'),
    'simulation_interfaces/msg/SimulatorFeatures.msg': (
        (BUILD_RAW_SOURCE, 'index id 66513011090'),
        '8e84a612f3e986b8c4eeb9e710ea3bddf5cdead143e39a4ea1f544aeb191f569'),
    'simulation_interfaces/msg/Spawnable.msg': (
        (BUILD_RAW_SOURCE, 'index id 66730755035'),
        '7c6cf841b5074177e377e327ffbeca80dbcf76389beed7b3a8b86c9443730e8a'),
    'simulation_interfaces/msg/TagsFilter.msg': (
        (SIM_RELEASE, SIM_1_0_0),
        '8728ce945c430541ab5345927165d8012c13708a2cab079c9c773404005b5144'),
    'simulation_interfaces/msg/WorldResource.msg': (
        (SIM_RELEASE, '95e91f4d42065338bf9eb93fcc52f59a07527ed7'),
        '7285ee5879a58046941f2aaff1056853ccfbb535617ad436486810c27e1c46c3'),
    'simulation_interfaces/srv/DeleteEntity.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '85c2cd544cf51d1f0224ea72bb939f3ae2f6b84627e66c6684b8311a47a65a12'),
    'simulation_interfaces/srv/GetAvailableWorlds.srv': (
        (SIM_RELEASE, '00eb28cc3c68bce74df3f38a5f1fc802394be649'),
        '5535bb997135a3eea7b5b30271d79ee0704a3f240641ff72fdfef7829d434017'),
    'simulation_interfaces/srv/GetCurrentWorld.srv': (
        (SIM_RELEASE, '6a4893647055c6d217a9384c9685c32369d18b13'),
        '969da224c615bafb5d625ef871c54359643b0ec0d098b2c1b328bd0929acc989'),
    'simulation_interfaces/srv/GetEntities.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '58fb3888eb8268f3eb894815e33183fa3cfbabbf56e7f1611b8568d9d638f190'),
    'simulation_interfaces/srv/GetEntitiesStates.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '61756084de3327721e0240dcc75818fc9fe15f8a152e58ef1b7fe4a0bc2803bb'),
    'simulation_interfaces/srv/GetEntityBounds.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'e9cd28c4ab9c4a4f5ed18e3e99af58d0949c23943b1e8ccc69facd9ccdf35ae3'),
    'simulation_interfaces/srv/GetEntityInfo.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '2defc62b4f393d889e419e32999c99aa20d1b3f5d553721b029c3c1b0076ea4f'),
    'simulation_interfaces/srv/GetEntityState.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'ba4d05270ea30c7cd3d8edfdc5387f003f28a6918e5541a1c64a3f842b8265bc'),
    'simulation_interfaces/srv/GetNamedPoseBounds.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'e37625f43991195c2b109d7f2f9096f073c5aebbe0ca95c2f65512b15d34c676'),
    'simulation_interfaces/srv/GetNamedPoses.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'd346f743778369c14f29db79c65504c398778923e9be7ba0421386968315e83c'),
    'simulation_interfaces/srv/GetSimulationState.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '18109443f51f7352e82d6583192aac821774c4d7f78f246605b467e0ce65b653'),
    'simulation_interfaces/srv/GetSimulatorFeatures.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '61f298688e201f1dea456ee0f08e785e8d0e646692b4fd3561e8122dca508650'),
    'simulation_interfaces/srv/GetSpawnables.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'b3d5712132c24d11c66784bc68715c04ba69ccb7b8ac84aca4bdf2a25afc4640'),
    'simulation_interfaces/srv/LoadWorld.srv': (
        (SIM_RELEASE, '05dce124c006c42e048b953a69d485edf604cf81'),
        '19b68a19ac2a62a1bb9aec78043f22f43c96d6ac3f72404b402eb6dc68876953'),
    'simulation_interfaces/srv/ResetSimulation.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'ba46f990b3c6b589feda5217a4cf5ae877324af5c8b95e565d3b32b3dedaf9d8'),
    'simulation_interfaces/srv/SetEntityInfo.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        'bae6ba035eefe6f876488e05c7b4c2670806c8bfd9006089c99fa7b48e73e630'),
    'simulation_interfaces/srv/SetEntityState.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '45e3db90851201307c13d3e08e5a073af8cbec17e8b78042a618fe1ff7513451'),
    'simulation_interfaces/srv/SetSimulationState.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '3cb6d170c9b46a0a63de460bb76713d82188ad4e8956c56ad4a7e6f0e695a5ea'),
    'simulation_interfaces/srv/SpawnEntity.srv': (
        (SIM_RELEASE, '2d672a391ee8025aee0e499a38866d953c6ccca3'),
        'ce4ed3933643045dc66b47e4260eb7664b222a424b96ce4182a2a45006d2e12a'),
    'simulation_interfaces/srv/StepSimulation.srv': (
        (SIM_RELEASE, SIM_1_0_0),
        '22fcbf9c325cd020f0fef4e4315415706576418d5fcbc239feb21b56b0ba386a'),
    'simulation_interfaces/srv/UnloadWorld.srv': (
        (SIM_RELEASE, 'd1f5700b06412092ad6df2ce00b39b6e400049fb'),
        '248abc4f79bbc7cef956f1d40d12b72516ebe1044c671b9d15b100391ec3fe67'),
    'simulation_interfaces/action/SimulateSteps.action': (
        (SIM_RELEASE, SIM_1_0_0),
        'aa0bc6ce60cac627f62a74b73e81e85a16fcdb316891f26f3a7fbad8c2971fb1'),

}

#: RIHS01 hashes of real builds (see the module docstring for where each was read).
REFERENCE_HASHES = {
    'tf2_msgs/msg/TFMessage':
        'e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087',
    'simulation_interfaces/msg/Bounds':
        'e8624fe51f0f5548197542697d924c5699ac7198f1e4c68e50c3ca2af73f5b3f',
    'simulation_interfaces/msg/EntityCategory':
        '43bdf7933fddf75f6970f7a8fe7078524355d821d390b3954bb46ac36c03dfe1',
    'simulation_interfaces/msg/EntityFilters':
        '8e7b12e8ea062f14c55de4877221fe1b7cd9749665a7ad8a4ab855fc4b148303',
    'simulation_interfaces/msg/EntityState':
        '2e0464a85eb80a939025075d6c20761eca6a4cb9d6baf2c0ba373467c8b598d0',
    'simulation_interfaces/msg/Resource':
        '2bb1939cf80f8d2f284afba53cbec60b5ff33759bd39b714128ea8867a34c51a',
    'simulation_interfaces/msg/Result':
        'cf43a306adff3337a0a47143d8f5689933bc70a30478f13b077dc1fe3bc5ad17',
    'simulation_interfaces/srv/StepSimulation':
        '913fe0653690ce6bf8f09f316e6a626747012e9fca31e26719910d417aa8565c',
    'simulation_interfaces/srv/StepSimulation_Request':
        'cda33f6887815f3dce0f90e61fd8efd39bda13ae264ddede15c33fbad890630e',
    'simulation_interfaces/srv/StepSimulation_Response':
        '5b4acf2d0ce7c3fc125d0bef2acb9b5a81377e80db6b696b81beeffb9824fb5c',
}


def _import(module):
    try:
        return __import__(module, fromlist=['_'])
    except ImportError as exc:  # not skipped: make setup builds them
        pytest.fail(f'{module} does not import ({exc}); run make setup '
                    '(tools/build_interfaces.py)')


def _transforms():
    from geometry_msgs.msg import TransformStamped
    a = TransformStamped()
    a.header.stamp.sec, a.header.stamp.nanosec = 12, 345
    a.header.frame_id, a.child_frame_id = 'world', 'rear_frame'
    a.transform.translation.x, a.transform.rotation.z, a.transform.rotation.w = 1.5, 0.6, 0.8
    b = TransformStamped()
    b.header.frame_id, b.child_frame_id = 'rear_frame', 'front_frame'
    b.transform.translation.y = -0.25
    return [a, b]


# -- (a) import and serialize ------------------------------------------------------------------

def test_interfaces_import():
    tf_msg = _import('tf2_msgs.msg')
    assert tf_msg.TF2Error.NO_ERROR == 0 and tf_msg.TF2Error.TRANSFORM_ERROR == 6
    assert _import('tf2_msgs.srv').FrameGraph.Response().frame_yaml == ''
    assert hasattr(_import('tf2_msgs.action').LookupTransform, 'Goal')
    srv = _import('simulation_interfaces.srv')
    msg = _import('simulation_interfaces.msg')
    action = _import('simulation_interfaces.action')
    assert srv.StepSimulation.Request().steps == 1
    assert srv.StepSimulation.Response().result.result == 0
    assert msg.SimulationState.STATE_PAUSED == 2
    assert msg.SimulatorFeatures.STEP_SIMULATION_MULTIPLE == 32
    assert srv.LoadWorld.Request().world_resource.uri == ''
    assert action.SimulateSteps.Feedback().remaining_steps == 0


def test_tfmessage_round_trips_through_cdr():
    from rclpy.serialization import deserialize_message, serialize_message
    TFMessage = _import('tf2_msgs.msg').TFMessage
    msg = TFMessage(transforms=_transforms())
    data = serialize_message(msg)
    back = deserialize_message(data, TFMessage)
    assert back == msg
    assert [t.child_frame_id for t in back.transforms] == ['rear_frame', 'front_frame']
    assert back.transforms[0].transform.rotation.w == 0.8
    assert back.transforms[0].header.stamp.nanosec == 345


def test_simulation_service_round_trips_through_cdr():
    from rclpy.serialization import deserialize_message, serialize_message
    srv = _import('simulation_interfaces.srv')
    req = srv.StepSimulation.Request(steps=7)
    assert deserialize_message(serialize_message(req), srv.StepSimulation.Request).steps == 7
    res = srv.SetSimulationState.Response()
    res.result.result, res.result.error_message = 3, 'not paused'
    back = deserialize_message(serialize_message(res), srv.SetSimulationState.Response)
    assert (back.result.result, back.result.error_message) == (3, 'not paused')


# -- (b) a /tf publisher and subscriber in one process -----------------------------------------

def test_tf_publisher_reaches_subscriber(ros_node):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    TFMessage = _import('tf2_msgs.msg').TFMessage
    from conftest import wait_until

    received = []
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    sub = ros_node.create_subscription(TFMessage, '/tf', received.append, qos)
    pub = ros_node.create_publisher(TFMessage, '/tf', qos)
    try:
        wait_until(lambda: pub.get_subscription_count() > 0, 10.0, 'the /tf subscription')
        sent = TFMessage(transforms=_transforms())
        deadline = time.monotonic() + 10.0
        while not received and time.monotonic() < deadline:
            pub.publish(sent)
            time.sleep(0.05)
        assert received, 'no TFMessage arrived on /tf'
        assert received[0] == sent
        # The hash the C type support gives rmw (what the graph advertises) is Jazzy's too.
        ours = [info for info in ros_node.get_publishers_info_by_topic('/tf')
                if info.node_name == ros_node.get_name()]
        assert ours and str(ours[0].topic_type_hash) == (
            'RIHS01_' + REFERENCE_HASHES['tf2_msgs/msg/TFMessage'])
    finally:
        ros_node.destroy_publisher(pub)
        ros_node.destroy_subscription(sub)


# -- (c) RIHS01 type hashes ---------------------------------------------------------------------

def rihs01(type_description_msg):
    """REP-2011 type version hash, as rosidl_generator_type_description computes it.

    The JSON of the TypeDescription message (type_description, referenced_type_descriptions)
    with every field's default_value removed, keys in message order, separators ', ' and ': ',
    ASCII only; its sha256 in hex, prefixed with RIHS01_.
    """
    def fields(fs):
        return [{'name': f['name'],
                 'type': {k: f['type'][k] for k in
                          ('type_id', 'capacity', 'string_capacity', 'nested_type_name')}}
                for f in fs]

    def individual(td):
        return {'type_name': td['type_name'], 'fields': fields(td['fields'])}

    hashable = {
        'type_description': individual(type_description_msg['type_description']),
        'referenced_type_descriptions': [
            individual(td) for td in type_description_msg['referenced_type_descriptions']],
    }
    text = json.dumps(hashable, ensure_ascii=True, allow_nan=False, separators=(', ', ': '))
    return 'RIHS01_' + hashlib.sha256(text.encode('utf-8')).hexdigest()


def _installed_hashes(package):
    """type name -> (hash in the installed .json, hash computed here), for all its types."""
    out = {}
    for path in sorted((SHARE / package).glob('*/*.json')):
        doc = json.loads(path.read_text())
        listed = {h['type_name']: h['hash_string'] for h in doc['type_hashes']}
        desc = doc['type_description_msg']
        # Services and actions: the file holds the top type; its parts are listed too, and
        # each part's own description is the referenced one plus what it references.
        out[desc['type_description']['type_name']] = (
            listed[desc['type_description']['type_name']], rihs01(desc))
        for name, value in listed.items():
            out.setdefault(name, (value, None))
    assert out, f'no type descriptions installed under {SHARE / package}'
    return out


@pytest.mark.parametrize('package', ['tf2_msgs', 'simulation_interfaces'])
def test_type_hashes_computed_here_equal_the_installed_ones(package):
    _import(package + '.msg')
    hashes = _installed_hashes(package)
    checked = {name: pair for name, pair in hashes.items() if pair[1] is not None}
    assert len(checked) >= (4 if package == 'tf2_msgs' else 35)
    for name, (installed, computed) in checked.items():
        assert computed == installed, name


def test_type_hashes_equal_reference_builds():
    hashes = {**_installed_hashes('tf2_msgs'), **_installed_hashes('simulation_interfaces')}
    for name, expected in REFERENCE_HASHES.items():
        assert hashes[name][0] == 'RIHS01_' + expected, name


# -- (d) the vendored files are the upstream texts ---------------------------------------------

def test_vendored_definitions_are_the_upstream_texts():
    vendored = sorted(p.relative_to(INTERFACES).as_posix()
                      for p in INTERFACES.glob('*/*/*')
                      if p.suffix in ('.msg', '.srv', '.action'))
    assert vendored == sorted(UPSTREAM), 'a definition was added or removed without provenance'
    for rel, (_source, digest) in UPSTREAM.items():
        actual = hashlib.sha256((INTERFACES / rel).read_bytes()).hexdigest()
        assert actual == digest, f'{rel} differs from the upstream text'


#: Built by make test only where the ros2 command-line tests run (launch_ros imports it).
TEST_ONLY = ('composition_interfaces',)


def test_installed_definitions_are_the_vendored_ones():
    installed_packages = {rel.split('/')[0] for rel in UPSTREAM
                          if rel.split('/')[0] not in TEST_ONLY or (SHARE / rel).parent.is_dir()}
    assert installed_packages >= {'tf2_msgs', 'simulation_interfaces'}
    for rel in UPSTREAM:
        if rel.split('/')[0] not in installed_packages:
            continue
        installed = SHARE / rel
        assert installed.read_bytes() == (INTERFACES / rel).read_bytes(), rel
