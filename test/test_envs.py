"""The Gymnasium environments ``bicycle_sim/BicycleBalance-v0`` (single and vector).

References: Gymnasium's own checker (``check_env``), n single environments for the vector one
(to :data:`TOL`: the batch engine's vector code and the Simulator's scalar code may fuse a
product and a sum differently, a last-bit difference once in thousands of steps), an
independent :class:`bicycle_sim.Simulator` stepped here for the fall and the dynamics, and
the reward formula evaluated here from the true state.
"""

import ast
import math
from pathlib import Path

import gymnasium
import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics.names import ROLL, ROLL_RATE, STEER, STEER_RATE, X_RATE, Y_RATE, YAW
from bicycle_sim.envs import ENV_ID
from bicycle_sim.envs.balance import BicycleBalanceEnv
from bicycle_sim.envs.baseline import evaluate, LQRPolicy
from bicycle_sim.envs.vector import BicycleBalanceVectorEnv

REPO = Path(__file__).resolve().parents[1]
#: The README's figure: mean return of the LQR baseline over seeds 0..19 (default options).
LQR_MEAN_RETURN = 992.13
#: The vector env against single envs: observations and rewards [rad, rad/s, m/s; reward].
TOL = 1e-12


def _true_observation(sim):
    q, u = sim.q, sim.u
    speed = u[X_RATE] * math.cos(q[YAW]) + u[Y_RATE] * math.sin(q[YAW])
    return np.array([q[ROLL], q[STEER], u[ROLL_RATE], u[STEER_RATE], speed])


@pytest.mark.parametrize('options', [{}, {'rear_wheel_torque': True, 'observation_noise': 0.02,
                                          'observation_delay': 3, 'control_period': 0.02}])
# The action space is the torques in N m, as the README documents (like Pendulum-v1's): the
# checker's advice to normalise it to [-1, 1] is expected and is not a failure.
@pytest.mark.filterwarnings('ignore:.*symmetric and normalized space:UserWarning')
def test_check_env_passes(options):
    from gymnasium.utils.env_checker import check_env
    env = BicycleBalanceEnv(**options)
    check_env(env, skip_render_check=True)
    assert env.action_space.shape == ((2,) if options else (1,))
    assert env.observation_space.shape == (5,) and env.observation_space.dtype == np.float64
    assert env.config.steps_per_period == (20 if options else 10)


def test_registered_on_import_with_both_entry_points():
    assert ENV_ID == 'bicycle_sim/BicycleBalance-v0' and ENV_ID in gymnasium.registry
    env = gymnasium.make(ENV_ID, target_speed=4.0)
    assert isinstance(env.unwrapped, BicycleBalanceEnv)
    assert env.unwrapped.config.target_speed == 4.0
    again = gymnasium.make('bicycle_sim.envs:' + ENV_ID)
    assert isinstance(again.unwrapped, BicycleBalanceEnv)
    envs = gymnasium.make_vec(ENV_ID, num_envs=3, vectorization_mode='vector_entry_point',
                              time_limit=2.0)
    assert isinstance(envs, BicycleBalanceVectorEnv) and envs.num_envs == 3
    assert envs.metadata['autoreset_mode'] == gymnasium.vector.AutoresetMode.NEXT_STEP
    assert envs.config.max_periods == 200
    assert envs.observation_space.shape == (3, 5) and envs.action_space.shape == (3, 1)


def test_the_setup_entry_point_registers_as_a_plugin_loader_would():
    """setup.py's ``gymnasium.envs`` entry point, loaded the way Gymnasium 0.26-0.29's
    ``load_plugin_envs`` did (the name is the namespace, the value module:function)."""
    import importlib
    from gymnasium.envs.registration import namespace, registry
    tree = ast.parse((REPO / 'setup.py').read_text())
    groups = next(ast.literal_eval(k.value) for node in ast.walk(tree)
                  if isinstance(node, ast.Call) for k in node.keywords
                  if k.arg == 'entry_points')
    (entry,) = groups['gymnasium.envs']
    name, value = (part.strip() for part in entry.split('='))
    module, attr = value.split(':')
    assert name == 'bicycle_sim'
    spec = registry.pop(ENV_ID)
    try:
        with namespace(name):
            getattr(importlib.import_module(module), attr)()
        assert registry[ENV_ID].entry_point == spec.entry_point
        assert registry[ENV_ID].vector_entry_point == spec.vector_entry_point
    finally:
        registry[ENV_ID] = spec


def _run(env, seed, actions):
    out = [env.reset(seed=seed)[0]]
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        out.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return out


def test_seeded_runs_are_reproducible():
    options = dict(observation_noise=[0.01, 0.01, 0.1, 0.1, 0.05], observation_delay=1)
    actions = np.random.default_rng(3).uniform(-2, 2, (60, 1))
    first = _run(BicycleBalanceEnv(**options), 7, actions)
    env = BicycleBalanceEnv(**options)
    second = _run(env, 7, actions)
    assert len(first) == 61
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)
    third = _run(env, 7, actions)   # the same env, reseeded
    for a, b in zip(first, third, strict=True):
        np.testing.assert_array_equal(a, b)
    other = _run(env, 8, actions)
    assert not np.array_equal(first[0], other[0])


def test_the_dynamics_are_the_simulators():
    env = BicycleBalanceEnv()
    obs, _ = env.reset(seed=5, options={'speed': 3.0, 'roll_rate': 0.3, 'roll': 0.0,
                                        'steer': 0.0, 'steer_rate': 0.0})
    sim = Simulator()
    sim.reset(speed=3.0, roll_rate=0.3)
    np.testing.assert_array_equal(obs, _true_observation(sim))
    for k in range(30):
        torque = 0.5 * math.sin(0.3 * k)
        obs, reward, *_ = env.step([torque])
        sim.step(10, steer_torque=torque)
        np.testing.assert_array_equal(obs, _true_observation(sim))
        v = _true_observation(sim)[4]
        assert reward == pytest.approx(1 - 0.1 * (v - 3.0) ** 2 - 0.01 * (torque / 10) ** 2,
                                       rel=0, abs=1e-15)


def test_termination_on_a_fall_at_the_first_step_beyond_the_limit():
    env = BicycleBalanceEnv(time_limit=100.0)
    env.reset(seed=1, options={'speed': 2.0, 'roll': 0.02, 'roll_rate': 0.0, 'steer': 0.0,
                               'steer_rate': 0.0})
    sim = Simulator()
    sim.reset(speed=2.0, roll=0.02)
    fell = None
    for period in range(1000):
        obs, reward, terminated, truncated, info = env.step([0.0])
        if terminated:
            break
    else:
        pytest.fail('the bicycle alone at 2 m/s did not fall')
    for step in range(1, 100000):   # the reference: one step at a time
        sim.step(1)
        if abs(sim.q[ROLL]) > math.pi / 4 or abs(sim.q[STEER]) > 1.4:
            fell = step
            break
    assert info['fallen'] and not info['diverged'] and not truncated
    assert info['time'] == pytest.approx(fell * 0.001, abs=1e-12) and period == (fell - 1) // 10
    np.testing.assert_array_equal(obs, _true_observation(sim))
    assert reward == pytest.approx(0.0 - 0.1 * (obs[4] - 3.0) ** 2, abs=1e-15)
    with pytest.raises(ValueError, match='the episode has ended'):
        env.step([0.0])


@pytest.fixture(scope='module')
def policy():
    """The LQR baseline of the default task (design: a few seconds)."""
    return LQRPolicy(BicycleBalanceEnv())


def test_truncation_at_the_time_limit(policy):
    env = BicycleBalanceEnv(time_limit=0.5)
    obs, _ = env.reset(seed=2)
    policy.reset()
    for period in range(1, 100):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        assert not terminated
        if truncated:
            break
    assert period == 50 and info['time'] == pytest.approx(0.5, abs=1e-12)


def test_actions_are_bounded_and_checked():
    env = BicycleBalanceEnv(rear_wheel_torque=True, max_steer_torque=2.0,
                            max_rear_wheel_torque=5.0)
    np.testing.assert_array_equal(env.action_space.low, [-2.0, -5.0])
    np.testing.assert_array_equal(env.action_space.high, [2.0, 5.0])
    twin = BicycleBalanceEnv(rear_wheel_torque=True, max_steer_torque=2.0,
                             max_rear_wheel_torque=5.0)
    env.reset(seed=4)
    twin.reset(seed=4)
    a = env.step([100.0, -100.0])
    b = twin.step([2.0, -5.0])   # the bounds: what the clipped action is
    np.testing.assert_array_equal(a[0], b[0])
    assert a[1] == b[1] == pytest.approx(1 - 0.1 * (a[0][4] - 3) ** 2 - 0.01 * 2, abs=1e-15)
    with pytest.raises(ValueError, match='the action must be finite'):
        env.step([math.nan, 0.0])
    with pytest.raises(ValueError, match=r'2 number\(s\) per environment'):
        env.step([1.0])


@pytest.mark.parametrize('options, message', [
    ({'speed_limit': 3}, "unknown option 'speed_limit'; the options are parameters, "
                         'target_speed, initial_speed,'),
    ({'control_period': 0.0105}, 'control_period must be a whole number of steps of dt'),
    ({'control_period': 0.0}, 'control_period must be finite and in (0, 1] s'),
    ({'observation_noise': -0.1}, 'observation_noise must be finite and in [0, 100]'),
    ({'observation_noise': [0.1, 0.1]}, 'observation_noise must be a standard deviation'),
    ({'observation_delay': 1.5}, 'observation_delay must be an integer number of control'),
    ({'fall_angle': 2.0}, 'fall_angle must be finite and in [0.01, 1.55] rad'),
    ({'initial_speed': (4.0, 3.0)}, 'initial_speed must be (low, high) with low <= high'),
    ({'initial_spread': (0.1, 0.1)}, 'initial_spread must be 4 half-widths'),
    ({'max_steer_torque': 'x'}, "max_steer_torque must be a real number, got 'x'"),
    ({'rear_wheel_torque': 1}, 'rear_wheel_torque must be True or False'),
    ({'render_mode': 'human'}, 'render_mode must be None'),
])
def test_bad_options_give_one_clear_error(options, message):
    for make in (BicycleBalanceEnv, lambda **kw: BicycleBalanceVectorEnv(2, **kw)):
        with pytest.raises(ValueError) as exc:
            make(**options)
        assert message in str(exc.value) and '\n' not in str(exc.value)


def test_bad_reset_options_give_one_clear_error():
    env = BicycleBalanceEnv()
    with pytest.raises(ValueError, match="reset option 'pitch' is not one of speed, roll"):
        env.reset(seed=0, options={'pitch': 0.1})
    with pytest.raises(ValueError, match='the initial roll 0.9 must be below fall_angle'):
        env.reset(seed=0, options={'roll': 0.9})
    envs = BicycleBalanceVectorEnv(3)
    with pytest.raises(ValueError, match="reset option 'speed' must be a number or 3 numbers"):
        envs.reset(seed=0, options={'speed': [1.0, 2.0]})
    with pytest.raises(ValueError, match='seed must be None, an integer or 3 seeds'):
        envs.reset(seed=[1, 2])
    with pytest.raises(ValueError, match=r'call reset\(\) before step\(\)'):
        envs.step(np.zeros((3, 1)))


def test_delay_and_noise():
    delayed = BicycleBalanceEnv(observation_delay=2)
    plain = BicycleBalanceEnv()
    noisy = BicycleBalanceEnv(observation_noise=[0.01, 0.02, 0.1, 0.2, 0.05])
    seen = {env: [env.reset(seed=9)[0]] for env in (delayed, plain, noisy)}
    for k in range(300):
        for env in seen:
            seen[env].append(env.step([0.3 * math.sin(0.05 * k)])[0])
    delayed, plain, noisy = (np.array(seen[env]) for env in (delayed, plain, noisy))
    np.testing.assert_array_equal(delayed[2:], plain[:-2])
    np.testing.assert_array_equal(delayed[:3], [plain[0]] * 3)
    error = noisy - plain
    np.testing.assert_allclose(error.std(axis=0), [0.01, 0.02, 0.1, 0.2, 0.05], rtol=0.15)
    assert np.all(np.abs(error.mean(axis=0)) < 3 * np.array([0.01, 0.02, 0.1, 0.2, 0.05])
                  / math.sqrt(len(error)))


def _compare(options, n, seed, steps, rng, threads=1):
    envs = BicycleBalanceVectorEnv(n, threads=threads, **options)
    singles = [BicycleBalanceEnv(**options) for _ in range(n)]
    obs, _ = envs.reset(seed=seed)
    seeds = seed if isinstance(seed, list) else [seed + i for i in range(n)]
    np.testing.assert_array_equal(obs, [env.reset(seed=s)[0] for env, s in zip(singles, seeds)])
    autoreset = [False] * n
    counts = {'terminated': 0, 'truncated': 0}
    for _ in range(steps):
        actions = rng.uniform(-1, 1, envs.action_space.shape) * envs.config.action_bounds
        obs, rewards, terminated, truncated, _ = envs.step(actions)
        for i, env in enumerate(singles):
            if autoreset[i]:
                expected = (env.reset()[0], 0.0, False, False)
            else:
                expected = env.step(actions[i])[:4]
            np.testing.assert_allclose(obs[i], expected[0], rtol=0.0, atol=TOL)
            assert rewards[i] == pytest.approx(expected[1], rel=0.0, abs=TOL)
            assert (terminated[i], truncated[i]) == expected[2:]
            autoreset[i] = expected[2] or expected[3]
        counts['terminated'] += int(terminated.sum())
        counts['truncated'] += int(truncated.sum())
    return counts


@pytest.mark.slow
def test_the_vector_env_equals_single_envs():
    rng = np.random.default_rng(11)
    options = dict(time_limit=1.5, rear_wheel_torque=True, observation_noise=0.01,
                   observation_delay=2, max_steer_torque=4.0, initial_speed=(1.0, 2.0))
    counts = _compare(options, 5, 100, 300, rng)
    # Falls, time limits and next-step autoresets all happened.
    assert counts['terminated'] >= 3 and counts['truncated'] >= 3
    counts = _compare({'time_limit': 0.3}, 4, [3, 1, 4, 1], 70, rng, threads=2)
    assert counts['truncated'] >= 4


def test_the_vector_env_equals_gymnasiums_sync_vector_env():
    """Gymnasium's own SyncVectorEnv of the single env (its next-step autoreset) as the
    reference of the autoreset semantics."""
    import warnings
    options = dict(time_limit=1.0, initial_speed=(1.0, 1.5), max_steer_torque=6.0)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')   # the checker's advice on normalised actions
        sync = gymnasium.make_vec(ENV_ID, num_envs=3, vectorization_mode='sync', **options)
    ours = gymnasium.make_vec(ENV_ID, num_envs=3, vectorization_mode='vector_entry_point',
                              **options)
    np.testing.assert_array_equal(sync.reset(seed=21)[0], ours.reset(seed=21)[0])
    rng = np.random.default_rng(5)
    ended = np.zeros(2, dtype=int)
    for _ in range(250):
        actions = rng.uniform(-6.0, 6.0, (3, 1))
        expected, got = sync.step(actions), ours.step(actions)
        for a, b in zip(expected[:2], got[:2]):
            np.testing.assert_allclose(a, b, rtol=0.0, atol=TOL)
        for a, b in zip(expected[2:4], got[2:4]):
            np.testing.assert_array_equal(a, b)
        ended += [int(np.sum(got[2])), int(np.sum(got[3]))]
    assert np.all(ended >= 2), ended   # falls and time limits, each autoreset


def test_vector_reset_options_per_member():
    envs = BicycleBalanceVectorEnv(3)
    obs, info = envs.reset(seed=0, options={'speed': [2.0, 3.0, 4.0], 'roll': 0.0,
                                            'steer': 0.0, 'roll_rate': 0.0, 'steer_rate': 0.0})
    np.testing.assert_allclose(obs[:, 4], [2.0, 3.0, 4.0], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(obs[:, :4], 0.0)
    assert set(info) >= {'time', 'fallen', 'diverged'}


@pytest.mark.slow
def test_the_lqr_baseline_keeps_the_bicycle_up(policy):
    env = BicycleBalanceEnv()
    returns = evaluate(policy, env, seeds=range(20))
    assert len(returns) == 20 and np.all(returns > 950)   # never fell: > 950 periods up
    assert returns.mean() == pytest.approx(LQR_MEAN_RETURN, abs=0.01)
    env.action_space.seed(0)
    random = evaluate(lambda obs: env.action_space.sample(), env, seeds=range(3))
    assert np.all(random < 500)
