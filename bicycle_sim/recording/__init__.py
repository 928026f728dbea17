"""Recording runs (ROS-free): message definitions, the MCAP writer and reader, runs, analysis
and replay.
"""

from bicycle_sim.errors import RecordingError  # noqa: F401
from bicycle_sim.recording.definitions import (  # noqa: F401
    DEFINITION_SEPARATOR, interface_share_dirs, message_definition, PRIMITIVE_TYPES, type_hash)
from bicycle_sim.recording.reader import (  # noqa: F401
    read_mcap, RecordedMessage, RecordingContents)
from bicycle_sim.recording.writer import McapRecorder, qos_profile, Topic  # noqa: F401
