"""Observation and action spaces: real Gymnasium spaces when gymnasium is importable, else small
equivalents with the same attributes (shape, low, high, n, dtype, sample(), contains())."""
import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym
except ImportError:
    _gym = None


class Box:
    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.shape = shape
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
        self.np_random = np.random.default_rng(seed)

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self.np_random.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Discrete:
    def __init__(self, n, seed=None):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.np_random = np.random.default_rng(seed)

    def sample(self):
        return int(self.np_random.integers(self.n))

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)

    def __repr__(self):
        return f"Discrete({self.n})"


class Tuple:
    def __init__(self, spaces):
        self.spaces = tuple(spaces)

    def __getitem__(self, i):
        return self.spaces[i]

    def __len__(self):
        return len(self.spaces)

    def sample(self):
        return tuple(s.sample() for s in self.spaces)

    def contains(self, x):
        return len(x) == len(self.spaces) and all(s.contains(v) for s, v in zip(self.spaces, x))

    def seed(self, seed=None):
        for i, s in enumerate(self.spaces):
            s.seed(None if seed is None else seed + i)

    def __repr__(self):
        return f"Tuple({', '.join(map(repr, self.spaces))})"


def box(low, high, dtype=np.float32):
    low = np.asarray(low, dtype=dtype)
    high = np.asarray(high, dtype=dtype)
    if _gym is not None:
        return _gym.spaces.Box(low, high, dtype=dtype)
    return Box(low, high, low.shape, dtype)


def discrete(n):
    return _gym.spaces.Discrete(n) if _gym is not None else Discrete(n)


def tuple_space(spaces):
    return _gym.spaces.Tuple(spaces) if _gym is not None else Tuple(spaces)
