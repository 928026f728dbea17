"""The compiled and pure-NumPy backends, the code cache and the names mapping."""

import subprocess
import sys
import warnings

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics import backend
from bicycle_sim.dynamics import codegen
from bicycle_sim.dynamics import names


@pytest.fixture(scope='module')
def pair():
    compiled = Simulator(backend='compiled')
    numpy_ = Simulator(backend='numpy')
    return compiled, numpy_


def test_backends_agree_on_accelerations_at_random_states(pair):
    compiled, numpy_ = pair
    rng = np.random.default_rng(7)
    for _ in range(20):
        state = dict(speed=rng.uniform(-6, 8), roll=rng.uniform(-0.6, 0.6),
                     steer=rng.uniform(-1.0, 1.0), roll_rate=rng.uniform(-1, 1),
                     steer_rate=rng.uniform(-2, 2), yaw=rng.uniform(-3, 3))
        torques = dict(roll_torque=rng.uniform(-5, 5), rear_wheel_torque=rng.uniform(-5, 5),
                       steer_torque=rng.uniform(-5, 5))
        compiled.reset(**state)
        numpy_.reset(**state)
        np.testing.assert_allclose(numpy_.q, compiled.q, rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(numpy_.u, compiled.u, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(numpy_.accelerations(**torques),
                                   compiled.accelerations(**torques), rtol=1e-11, atol=1e-11)
        assert numpy_.energy() == pytest.approx(compiled.energy(), rel=1e-14)


def test_backends_agree_on_a_trajectory(pair):
    compiled, numpy_ = pair
    for sim in pair:
        sim.reset(speed=3.0, roll_rate=0.5, steer=0.1)
        sim.step(200, steer_torque=0.5, rear_wheel_torque=-1.0)
    np.testing.assert_allclose(numpy_.q, compiled.q, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(numpy_.u, compiled.u, rtol=1e-11, atol=1e-12)
    for a, b in zip(numpy_.points().values(), compiled.points().values()):
        np.testing.assert_allclose(a, b, atol=1e-13)


def test_no_compiler_falls_back_to_numpy_with_one_warning(monkeypatch):
    monkeypatch.setattr(codegen, 'find_compiler', lambda: None)
    monkeypatch.setattr(backend, '_warned_no_compiler', False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        first = Simulator()
        second = Simulator()
    assert first.backend == second.backend == 'numpy'
    messages = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert len(messages) == 1 and 'no C compiler' in messages[0]
    with pytest.raises(RuntimeError, match='no C compiler'):
        Simulator(backend='compiled')


def test_unknown_backend_is_rejected():
    with pytest.raises(ValueError, match="backend must be 'auto', 'compiled' or 'numpy'"):
        Simulator(backend='fortran')


def test_cache_root_is_overridable(monkeypatch, tmp_path):
    monkeypatch.setenv('BICYCLE_SIM_CACHE_DIR', str(tmp_path / 'c'))
    assert codegen.cache_root() == tmp_path / 'c'
    monkeypatch.delenv('BICYCLE_SIM_CACHE_DIR')
    monkeypatch.setenv('XDG_CACHE_HOME', str(tmp_path / 'x'))
    assert codegen.cache_root() == tmp_path / 'x' / 'bicycle_sim'


def test_cache_key_changes_with_tool_versions_and_compiler(monkeypatch):
    key = codegen.model_key()
    real_version = codegen.importlib.metadata.version
    monkeypatch.setattr(codegen.importlib.metadata, 'version',
                        lambda name: '0.0' if name == 'sympy' else real_version(name))
    assert codegen.model_key() != key
    monkeypatch.undo()
    assert codegen.model_key() == key
    assert codegen.compiled_key('/usr/bin/cc') != codegen.compiled_key(None)


def test_generated_code_is_cached_and_not_rebuilt(tmp_path):
    """A fresh process with a warm cache loads without importing sympy."""
    directory = codegen.ensure_expressions()
    assert (directory / 'model_expr.py').exists()
    code = ('import sys; from bicycle_sim import Simulator; s = Simulator(); '
            's.reset(speed=4.6); s.step(10); '
            'print(s.backend, "sympy" in sys.modules)')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ['compiled', 'False']


def test_names_document_every_entry():
    for group in (names.COORDINATES, names.SPEEDS, names.INPUTS):
        for entry in group:
            assert entry.unit and len(entry.description) > 20, entry
    assert [e.symbol for e in names.COORDINATES] == [f'q{i}' for i in range(1, 9)]
    assert [e.symbol for e in names.SPEEDS] == [f'u{i}' for i in range(1, 9)]
    assert names.INPUT_NAMES == ('roll_torque', 'rear_wheel_torque', 'steer_torque')
    assert len(set(names.COORDINATE_NAMES + names.SPEED_NAMES)) == 16
    # the integrated state is the independent coordinates and speeds
    sim_state = Simulator().state
    for name in names.INTEGRATED_STATE:
        assert name in sim_state
