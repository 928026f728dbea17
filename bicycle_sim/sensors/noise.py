"""The noise model of one sensor with several axes (ROS-free).

A sample of the exact value x at sample k (sample period dt = 1 / rate) reads::

    y_k = quantise(x_k + b_k + sigma n_k),  sigma = density sqrt(rate)
    b_0 = bias,  b_{k+1} = b_k + random_walk sqrt(dt) m_k

with n_k, m_k independent standard normal numbers (from the generator given, so a seed makes
the noise reproducible), ``density`` the white noise density [unit/sqrt(Hz)] (a datasheet's
"noise density", the continuous-time noise spectral density; its discrete-time standard
deviation at ``rate`` samples a second is density sqrt(rate), as in Kalibr's IMU noise model),
``bias`` the turn-on bias [unit], ``random_walk`` the bias random walk [unit/s/sqrt(Hz) =
unit/sqrt(s)] and quantisation to the nearest multiple of ``resolution`` [unit] (0: none).
With everything zero the values are returned exactly (the same floats).
"""

import math

import numpy as np

from bicycle_sim.dynamics.arguments import finite

__all__ = ['NoiseModel']


def _non_negative(name, value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a number >= 0, got {value!r}') from None
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f'{name} must be a finite number >= 0, got {value!r}')
    return value


class NoiseModel:
    """White noise, bias with random walk and quantisation of ``axes`` values (see the module
    docstring); ``rng`` a :class:`numpy.random.Generator`."""

    def __init__(self, rate_hz, rng, density=0.0, bias=0.0, random_walk=0.0, resolution=0.0,
                 axes=3, name='sensor'):
        rate_hz = float(rate_hz)
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            raise ValueError(f'{name} rate must be a finite number > 0 Hz, got {rate_hz!r}')
        self.rate_hz = rate_hz
        self.density = _non_negative(f'{name} noise density', density)
        self.bias = finite(f'{name} bias', bias)
        self.random_walk = _non_negative(f'{name} bias random walk', random_walk)
        self.resolution = _non_negative(f'{name} resolution', resolution)
        self.axes = int(axes)
        self.rng = rng
        #: Standard deviation [unit] of the white noise of one sample.
        self.sigma = self.density * math.sqrt(rate_hz)
        self._walk = self.random_walk * math.sqrt(1.0 / rate_hz)
        self.exact = self.sigma == 0.0 and self.bias == 0.0 and self._walk == 0.0 \
            and self.resolution == 0.0
        self.reset()

    def reset(self):
        """The bias back to its turn-on value."""
        self.current_bias = np.full(self.axes, self.bias)

    @property
    def variance(self):
        """Variance [unit^2] of one sample's error about the bias: white noise and
        quantisation (resolution^2 / 12); what the messages' covariance fields say."""
        return self.sigma ** 2 + self.resolution ** 2 / 12.0

    def apply(self, values):
        """The measured values (a new array) of the exact ``values`` (``axes`` numbers)."""
        values = np.array(values, dtype=float)
        if self.exact:
            return values
        y = values + self.current_bias
        if self.sigma:
            y += self.sigma * self.rng.standard_normal(self.axes)
        if self._walk:
            self.current_bias = self.current_bias + self._walk * self.rng.standard_normal(
                self.axes)
        if self.resolution:
            y = np.round(y / self.resolution) * self.resolution
        return y
