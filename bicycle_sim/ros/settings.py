"""Settings as ROS parameters: descriptors, declaration and live-update validation.

The settings themselves (names, defaults, units, ranges) are ROS-free
(:class:`bicycle_sim.interface.settings.SettingSpec`); this module turns them into rclpy
parameters for both nodes.
"""

import math

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType, SetParametersResult)
from rclpy.exceptions import ParameterException

from bicycle_sim.ros.runner import StartupError

_KINDS = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
          float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}


def parameter_descriptor(spec):
    """Return the ParameterDescriptor of a :class:`SettingSpec`."""
    descriptor = ParameterDescriptor(name=spec.name, type=_KINDS[type(spec.default)],
                                     description=spec.description, read_only=spec.read_only,
                                     additional_constraints=spec.constraints)
    if spec.range is not None:
        if isinstance(spec.default, int):
            descriptor.integer_range = [IntegerRange(
                from_value=spec.range[0], to_value=spec.range[1], step=0)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(spec.range[0]), to_value=float(spec.range[1]), step=0.0)]
    return descriptor


def declare_settings(node, specs):
    """Declare every :class:`SettingSpec` on node; return their values, name -> value."""
    for spec in specs:
        try:
            node.declare_parameter(spec.name, spec.default, parameter_descriptor(spec))
        except ParameterException as exc:
            raise StartupError(f'parameter {spec.name}: {exc}') from None
    return {spec.name: node.get_parameter(spec.name).value for spec in specs}


def validation_result(parameters, specs, check=None):
    """SetParametersResult of a live update (types and ranges are checked by rclpy).

    Refuses non-finite doubles; ``check(name, value)`` may raise ValueError for a setting
    whose value the ranges cannot judge.  Parameters not in ``specs`` are not judged.
    """
    problems = []
    for param in parameters:
        if param.name not in specs:
            continue
        value = param.value
        if isinstance(value, float) and not math.isfinite(value):
            problems.append(f'{param.name} must be finite, got {value!r}')
            continue
        if check is not None:
            try:
                check(param.name, value)
            except ValueError as exc:
                problems.append(str(exc))
    if problems:
        return SetParametersResult(successful=False, reason='; '.join(problems))
    return SetParametersResult(successful=True)
