"""Draw docs/sensors/imu.png: the recorded IMU of a headless run against the truth.

The run: ``simulate_to_mcap`` for 3 s with ``sensors`` on and the default (consumer MEMS)
noise, the benchmark bicycle at 4.6 m/s from a roll rate of 0.5 rad/s; the figure is what
``bicycle_sim analyze RUN.mcap --plots DIR`` writes as imu.png.

Usage: ``python docs/sensors_figure.py``.
"""

import pathlib
import tempfile

from bicycle_sim.recording.imu_analysis import plot_imu
from bicycle_sim.recording.runs import load_run
from bicycle_sim.ros.headless import simulate_to_mcap

OUT = pathlib.Path(__file__).resolve().parent / 'sensors'


def main():
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / 'sensors.mcap'
        simulate_to_mcap(path, 3.0, {'sensors': True}, progress=False)
        OUT.mkdir(exist_ok=True)
        print(plot_imu(load_run(path), OUT))


if __name__ == '__main__':
    main()
