"""Old-gym (0.10-style) environments over the client, for agents written against gym-platform:
the reference MP-DQN run scripts, for one, run unmodified against an env server once
`install_gym_platform(target)` has put this module's Platform-v0 where they import it from.

    import mpdqn.gym_compat as compat
    compat.install_gym_platform("127.0.0.1:50051")   # `import gym_platform` now registers ours
    env = gym.make("Platform-v0")                     # TimeLimit(PlatformV0), as gym-platform's

`PlatformV0` has gym-platform's interface: observation (state, steps) with the 9 features in
[0, 1] (float32 here) and the sub-steps of the last action; actions (index, (array([run]),
array([hop]), array([leap]))) in the native units (the script's own wrappers scale them);
`step` returns (observation, reward, terminal, {}); `seed(s)` opens a new session seeded s (the
next `reset` returns its first observation), as gym-platform's `seed` reseeds its generator.
Needs a `gym` module (gym 0.10, or any stand-in with `gym.Env`, `gym.spaces` and
`gym.envs.registration.register`)."""
import sys
import types

import numpy as np

from .env import Client

_TARGET = {"target": None, "kwargs": {}}


def _gym():
    import gym  # the agent's own gym (or stand-in)
    return gym


PlatformV0 = None  # the gym.Env subclass, once install_gym_platform() has made it


def make_platform_class():
    """The Platform-v0 class, a subclass of the importable gym's Env."""
    gym = _gym()
    spaces = gym.spaces

    class PlatformV0(gym.Env):
        metadata = {"render.modes": []}

        def __init__(self, target=None, **client_kwargs):
            self._client = Client(target or _TARGET["target"], **(client_kwargs or _TARGET["kwargs"]))
            spec = self._client.spec("platform", scale_actions=False, scale_observations=False)
            self._spec = spec
            self.action_space = spaces.Tuple((
                spaces.Discrete(spec.num_actions),
                spaces.Tuple(tuple(
                    spaces.Box(low=np.array([p.low]), high=np.array([p.high]), dtype=np.float32)
                    for a in spec.actions for p in a.parameters)),
            ))
            self.observation_space = spaces.Tuple((
                spaces.Box(low=0., high=1., shape=(spec.observation_size,), dtype=np.float32),
                spaces.Discrete(200),
            ))
            self._vec = None
            self.seed()

        def seed(self, seed=None):
            if seed is None:
                seed = int(np.random.SeedSequence().entropy % (1 << 31))
            if self._vec is not None:
                self._vec.close()
            self._vec = self._client.make_vec(
                "platform", 1, seed=int(seed), auto_reset=False,
                options={"scale_actions": False, "scale_observations": False})
            return [seed]

        def reset(self):
            return self._vec.reset()[0].astype(np.float64), 0

        def step(self, action):
            index, params = action
            flat = np.array([np.ravel(p)[0] for p in params], dtype=np.float32)
            obs, reward, terminated, truncated, info = self._vec.step(
                np.array([int(index)]), flat.reshape(1, -1))
            done = bool(terminated[0] or truncated[0])
            state = info["final_observation"][0] if done else obs[0]
            return (state.astype(np.float64), int(info["substeps"][0])), float(reward[0]), done, {}

        def render(self, mode="human"):
            pass

        def close(self):
            if self._vec is not None:
                self._vec.close()
                self._vec = None
            self._client.close()

    return PlatformV0


def install_gym_platform(target, **client_kwargs):
    """Makes `import gym_platform` register this module's Platform-v0 (max_episode_steps=200, as
    gym-platform registers it), served by the env server at `target`."""
    _TARGET["target"], _TARGET["kwargs"] = target, client_kwargs
    gym = _gym()
    global PlatformV0
    PlatformV0 = make_platform_class()
    module = types.ModuleType("gym_platform")
    module.__doc__ = "mpdqn.gym_compat's stand-in: Platform-v0 served by " + target
    envs = types.ModuleType("gym_platform.envs")
    envs.PlatformEnv = PlatformV0
    module.envs = envs
    sys.modules["gym_platform"] = module
    sys.modules["gym_platform.envs"] = envs
    registry = gym.envs.registration.registry
    if "Platform-v0" not in getattr(registry, "env_specs", {}):
        gym.envs.registration.register(id="Platform-v0", entry_point="gym_platform.envs:PlatformEnv",
                                       max_episode_steps=200)
    return PlatformV0
