"""The exceptions of bicycle_sim: one hierarchy with a common base, :class:`BicycleSimError`.

Each message names what is wrong (the file, key, value or topic) and what is allowed, so a
command-line verb can print it as one ``error: ...`` line.
"""


class BicycleSimError(Exception):
    """The base of every error bicycle_sim raises on purpose."""


class ParameterError(BicycleSimError, ValueError):
    """Invalid bicycle parameters; the message lists every problem found, one per line.

    Attributes
    ----------
    problems : list of str
        One self-contained sentence per problem, naming the key, the bad value and what is
        allowed, prefixed with ``path:line:`` when the parameters came from a file.
    source : str or None
        The file the parameters came from, if any.

    """

    def __init__(self, problems, source=None):
        """Build the error from a list of problem descriptions and the optional file path."""
        self.problems = list(problems)
        self.source = None if source is None else str(source)
        count = len(self.problems)
        where = f' from {self.source}' if self.source else ''
        header = f'invalid bicycle parameters{where}: {count} problem{"s" * (count != 1)}'
        super().__init__('\n'.join([header] + ['  ' + problem for problem in self.problems]))

    def __reduce__(self):
        """Pickle with the original arguments (the default would pass only the message)."""
        return (type(self), (self.problems, self.source))


class IntegrationError(BicycleSimError, RuntimeError):
    """The model cannot be evaluated at a state (the state is left at the last good one).

    ``code`` is the backend's error code, ``reason`` its meaning in words.
    """

    def __init__(self, code, reason, time=None):
        self.code = code
        self.reason = reason
        self.time = time
        where = '' if time is None else f' at t = {time:.6f} s'
        super().__init__(f'integration failed{where}: {reason}')

    def __reduce__(self):
        """Pickle with the original arguments."""
        return (type(self), (self.code, self.reason, self.time))


class BuildError(BicycleSimError, RuntimeError):
    """The C compiler failed on the generated code."""


class RecordingError(BicycleSimError, RuntimeError):
    """A recording cannot be written or read; the message names the file and the problem."""


class RunError(BicycleSimError, ValueError):
    """A file is not a usable run; the message says which file and what is missing."""


class MissingDependencyError(BicycleSimError, ImportError):
    """An optional feature's package is not installed; the message (one line) names the
    optional group that has it (requirements/<group>.txt, the extra bicycle_sim[<group>])."""


#: Import names whose pip package is named otherwise.
PIP_NAMES = {'foxglove': 'foxglove-sdk'}


def missing_dependency(feature, group, exc):
    """The :class:`MissingDependencyError` of ``feature`` (what needs the package, e.g. ``'the
    Foxglove view'``), whose import failed with the ImportError ``exc``."""
    module = (getattr(exc, 'name', None) or '').partition('.')[0]
    what = PIP_NAMES.get(module, module) or 'a package'
    return MissingDependencyError(
        f'{what} is not installed: {feature} needs the optional group {group} '
        f'(pip install -r requirements/{group}.txt, or pip install -e ".[{group}]", in the '
        'repository)', name=module or None)
