"""Recording runs (ROS-free): message definitions, the MCAP writer and reader, runs, analysis
and replay.
"""

from bicycle_sim.errors import RecordingError  # noqa: F401
from bicycle_sim.recording.writer import (  # noqa: F401
    DEFINITION_SEPARATOR, McapRecorder, PRIMITIVE_TYPES, RecordedMessage, RecordingContents,
    Topic, interface_share_dirs, message_definition, qos_profile, read_mcap, type_hash)
