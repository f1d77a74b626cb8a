"""What a sweep runs: the episodes drawn from a grid or a random sampler over doors, start poses,
noise, seeds and profiles.

A sweep is described by parameters, each with a list of values (grid: every combination;
random: one drawn per episode) or, for the random sampler, a range ``{min, max}`` drawn
uniformly. Parameter names are the `DoorSpec` fields (``width``, ``hinge``, ``handle_height``,
...) and the episode's own: ``start`` (x, y, yaw triples in the doorway frame), ``start_x``,
``start_y``, ``start_yaw`` (instead of ``start``), ``profile``, ``noise_pos`` [m], ``noise_ang``
[rad], ``odometry_noise`` and ``seed``. The same description comes from options or a TOML file::

    mode = "random"     # or "grid" (default)
    n = 200             # episodes (random only)
    seed = 1            # of the sampler (random only)

    [params]
    hinge = ["left", "right"]
    width = { min = 0.75, max = 1.1 }
    start = [[-1.8, 0.3, 0.0], [-2.2, -0.8, 1.2]]
    profile = ["fast"]
"""

from __future__ import annotations

import itertools
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["EPISODE_PARAMS", "MODES", "EpisodeSpec", "SweepSpec"]

MODES = ("grid", "random")
DOOR_PARAMS = tuple(f.name for f in fields(DoorSpec))
EPISODE_PARAMS = (
    "start",
    "start_x",
    "start_y",
    "start_yaw",
    "profile",
    "noise_pos",
    "noise_ang",
    "odometry_noise",
    "seed",
)
PROFILES = ("thesis", "fast")
DEFAULT_START = (-1.8, 0.3, 0.0)


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode of a sweep: everything `open_door` needs, as plain JSON-ready values.

    Attributes:
        index: Position in the sweep (0-based).
        door: `DoorSpec` keyword arguments that differ from the default door.
        start: Start pose (x [m], y [m], yaw [rad]) in the doorway frame.
        profile: `thesis` or `fast`.
        noise_pos: Perception σ of positions [m].
        noise_ang: Perception σ of angles [rad].
        odometry_noise: The wheel-odometry error model is on.
        seed: Seed of every noise, and of the planner in a sweep's worker.
    """

    index: int
    door: dict[str, Any] = field(default_factory=dict)
    start: tuple[float, float, float] = DEFAULT_START
    profile: str = "thesis"
    noise_pos: float = 0.0
    noise_ang: float = 0.0
    odometry_noise: bool = False
    seed: int = 0

    def door_spec(self) -> DoorSpec:
        """The validated door."""
        return DoorSpec(**self.door)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return asdict(self)

    def open_door_kwargs(self) -> dict[str, Any]:
        """The keyword arguments of `dooropen.open_door` that run this episode:
        ``open_door(**spec.open_door_kwargs())``."""
        return {
            "door_spec": self.door_spec(),
            "start": self.start,
            "profile": self.profile,
            "noise": (self.noise_pos, self.noise_ang),
            "odometry_noise": self.odometry_noise,
            "seed": self.seed,
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> EpisodeSpec:
        """Inverse of `to_dict`."""
        return cls(
            index=int(d["index"]),
            door=dict(d.get("door", {})),
            start=tuple(float(v) for v in d["start"]),  # type: ignore[arg-type]
            profile=str(d["profile"]),
            noise_pos=float(d["noise_pos"]),
            noise_ang=float(d["noise_ang"]),
            odometry_noise=bool(d["odometry_noise"]),
            seed=int(d["seed"]),
        )


def _is_range(v: Any) -> bool:
    return isinstance(v, Mapping) and set(v) == {"min", "max"}


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: its sampler and its parameters (see the module docstring).

    Args:
        params: Parameter name → list of values, or (random mode) ``{"min": a, "max": b}``.
        mode: `grid` (every combination, in the order given) or `random` (`n` draws).
        n: Number of episodes of the random sampler.
        seed: Seed of the random sampler.

    Raises:
        InvalidSpecError: For unknown names, empty lists, ranges in a grid, or any episode
            whose door or start is invalid (the message names the episode and the valid names).
    """

    params: Mapping[str, Any] = field(default_factory=dict)
    mode: str = "grid"
    n: int = 0
    seed: int = 0

    def __post_init__(self) -> None:
        problems = []
        if self.mode not in MODES:
            problems.append(f"mode must be one of {list(MODES)}, got {self.mode!r}")
        known = (*DOOR_PARAMS, *EPISODE_PARAMS)
        for name, values in self.params.items():
            if name not in known:
                problems.append(f"unknown parameter {name!r}; valid: {sorted(known)}")
            elif _is_range(values):
                if self.mode != "random":
                    problems.append(f"{name}: a range {{min, max}} needs mode = 'random'")
                elif not all(isinstance(values[k], (int, float)) for k in ("min", "max")):
                    problems.append(f"{name}: min and max must be numbers, got {values!r}")
                elif not values["min"] <= values["max"]:
                    problems.append(f"{name}: min must be <= max, got {values!r}")
            elif isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
                problems.append(f"{name}: expected a list of values, got {values!r}")
            elif len(values) == 0:
                problems.append(f"{name}: the list of values is empty")
        if "start" in self.params and any(
            k in self.params for k in ("start_x", "start_y", "start_yaw")
        ):
            problems.append("give either start or start_x/start_y/start_yaw, not both")
        if self.mode == "random" and not (isinstance(self.n, int) and self.n > 0):
            problems.append(f"random mode needs n > 0 episodes, got {self.n!r}")
        if self.mode == "grid" and self.n not in (0, None):
            problems.append("n is for mode = 'random'; a grid runs every combination")
        if problems:
            raise InvalidSpecError(problems)
        self.episodes()  # validates every episode

    @classmethod
    def from_toml(cls, path: str | Path) -> SweepSpec:
        """Read a sweep from a TOML file (see the module docstring).

        Raises:
            InvalidSpecError: If the file is missing, not TOML, or describes no valid sweep.
        """
        p = Path(path)
        try:
            data = tomllib.loads(p.read_text())
        except OSError as exc:
            raise InvalidSpecError([f"cannot read sweep file {p}: {exc.strerror}"]) from None
        except tomllib.TOMLDecodeError as exc:
            raise InvalidSpecError([f"{p} is not valid TOML: {exc}"]) from None
        extra = set(data) - {"mode", "n", "seed", "params"}
        if extra:
            raise InvalidSpecError(
                [f"{p}: unknown keys {sorted(extra)}; valid: ['mode', 'n', 'params', 'seed']"]
            )
        return cls(
            params=data.get("params", {}),
            mode=data.get("mode", "grid"),
            n=data.get("n", 0),
            seed=data.get("seed", 0),
        )

    def varied(self) -> list[str]:
        """The parameters that take more than one value."""
        return [k for k, v in self.params.items() if _is_range(v) or len(v) > 1]

    def episodes(self) -> list[EpisodeSpec]:
        """Every episode of the sweep, in order."""
        if self.mode == "grid":
            names = list(self.params)
            draws = [
                dict(zip(names, combo, strict=True))
                for combo in itertools.product(*(self.params[k] for k in names))
            ]
        else:
            rng = np.random.default_rng(self.seed)
            draws = []
            for i in range(self.n):
                d: dict[str, Any] = {}
                for name, values in self.params.items():
                    if _is_range(values):
                        v = float(rng.uniform(values["min"], values["max"]))
                        d[name] = round(v, 6)
                    else:
                        d[name] = values[int(rng.integers(len(values)))]
                d.setdefault("seed", i)
                draws.append(d)
        out, problems = [], []
        for i, d in enumerate(draws):
            try:
                out.append(_episode(i, d))
            except InvalidSpecError as exc:
                problems += [f"episode {i} {d}: {p}" for p in exc.problems]
            if len(problems) > 10:
                break
        if problems:
            raise InvalidSpecError(problems)
        return out


def _episode(index: int, d: Mapping[str, Any]) -> EpisodeSpec:
    """One episode from one draw of the parameters (validated)."""
    problems: list[str] = []
    door = {k: v for k, v in d.items() if k in DOOR_PARAMS}
    try:
        DoorSpec(**door)
    except InvalidSpecError as exc:
        problems += exc.problems
    except TypeError as exc:
        problems.append(str(exc))
    start = list(d.get("start", DEFAULT_START))
    for k, key in enumerate(("start_x", "start_y", "start_yaw")):
        if key in d:
            start[k] = d[key]
    if len(start) != 3 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in start):
        problems.append(f"start must be three finite numbers x, y, yaw, got {start!r}")
    elif start[0] >= -0.45:
        problems.append(f"start x must be < -0.45 m (the robot's side), got {start[0]}")
    profile = d.get("profile", "thesis")
    if profile not in PROFILES:
        problems.append(f"profile must be one of {list(PROFILES)}, got {profile!r}")
    noise = []
    for key in ("noise_pos", "noise_ang"):
        v = d.get(key, 0.0)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            problems.append(f"{key} must be a finite number >= 0, got {v!r}")
            v = 0.0
        noise.append(float(v))
    odo = d.get("odometry_noise", False)
    if not isinstance(odo, bool):
        problems.append(f"odometry_noise must be true or false, got {odo!r}")
    seed = d.get("seed", 0)
    if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
        problems.append(f"seed must be an integer >= 0, got {seed!r}")
    if problems:
        raise InvalidSpecError(problems)
    return EpisodeSpec(
        index=index,
        door=door,
        start=tuple(float(v) for v in start),  # type: ignore[arg-type]
        profile=profile,
        noise_pos=noise[0],
        noise_ang=noise[1],
        odometry_noise=odo,
        seed=seed,
    )
