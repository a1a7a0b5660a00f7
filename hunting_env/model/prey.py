"""The prey's escape behaviours (section IV): straight, reactive (eq. 26) and random turns.

The prey runs at constant speed and steers with a turn rate ``omega_p``; every behaviour's
``omega_p`` is bounded by ``prey_omega_max``. A prey that is an agent may also control its
speed (``prey_action="turn_and_speed"``, :data:`PREY_ACTIONS`). Randomness comes in as arrays
of uniforms, so the functions stay pure.

Every behaviour is one entry of a registry (:class:`PreyBehaviour`: its name, its turn rate in
numpy and in scalar form, and whether the random-turn process drives it). The configuration's
``prey_mode`` names, a ``mixed`` episode's draw and both backends of the simulator read the
registry, so a behaviour is added by :func:`register_prey_behaviour` alone.

The model: docs/model.md, "The prey".
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import THETA, X, Y, clip_one, wrap_angle, wrap_angle_one
from hunting_env.model.noise import counter_uniform_one
from hunting_env.model.relative import R_EPS


def threat_direction(pursuers: np.ndarray, prey: np.ndarray) -> np.ndarray:
    """``angle(sum_i r_i / r_i^2)`` with ``r_i = p_prey - p_i`` (eq. 26): away from the pursuers,
    weighted by closeness. Shape ``(...)``; ``r_i`` is floored at :data:`R_EPS`."""
    dx = prey[..., None, X] - pursuers[..., X]
    dy = prey[..., None, Y] - pursuers[..., Y]
    weight = 1.0 / np.maximum(dx * dx + dy * dy, R_EPS * R_EPS)
    return np.arctan2((dy * weight).sum(axis=-1), (dx * weight).sum(axis=-1))


def reactive_turn_rate(pursuers: np.ndarray, prey: np.ndarray, k_omega: float) -> np.ndarray:
    """Eq. 26: ``omega_p = K_omega wrap(angle(sum_i r_i / r_i^2) - theta_p)``."""
    return k_omega * wrap_angle(threat_direction(pursuers, prey) - prey[..., THETA])


def update_random_turn(
    turn: np.ndarray,
    u_event: np.ndarray,
    u_value: np.ndarray,
    switch_probability: float,
    turn_rate: float,
) -> np.ndarray:
    """One step of the random-turn process: with probability ``switch_probability`` the turn
    rate is redrawn uniformly from ``[-turn_rate, turn_rate]``; otherwise it is kept."""
    redrawn = turn_rate * (2.0 * u_value - 1.0)
    return np.where(u_event < switch_probability, redrawn, turn)


def no_turn(pursuers: np.ndarray, prey: np.ndarray, k_omega: float) -> np.ndarray:
    """The straight runner's own turn rate: ``0``. Shape ``(...)``."""
    return np.zeros(prey.shape[:-1])


@njit
def no_turn_one(bodies, n, k_omega):
    """:func:`no_turn` for one episode."""
    return 0.0


@njit
def reactive_turn_rate_one(bodies, n, k_omega):
    """:func:`reactive_turn_rate` for one episode's ``bodies (n + 1, 4)``, the prey last."""
    sx = 0.0
    sy = 0.0
    for i in range(n):
        dx = bodies[n, X] - bodies[i, X]
        dy = bodies[n, Y] - bodies[i, Y]
        weight = 1.0 / max(dx * dx + dy * dy, R_EPS * R_EPS)
        sx += dx * weight
        sy += dy * weight
    return k_omega * wrap_angle_one(math.atan2(sy, sx) - bodies[n, THETA])


# --- the registry ------------------------------------------------------------------------------


class PreyBehaviour(NamedTuple):
    """One way for the prey to steer, as the registry holds it."""

    name: str
    """The value of ``HuntingConfig.prey_mode`` that selects it."""
    turn_rate: Callable[[np.ndarray, np.ndarray, float], np.ndarray]
    """``turn_rate(pursuers (..., n, 4), prey (..., 4), k_omega) -> (...)``: the prey's own turn
    rate, before the random turn is added and the bound ``prey_omega_max`` applied."""
    turn_rate_one: Callable[..., float]
    """``turn_rate_one(bodies (n + 1, 4), n, k_omega) -> float``: the same for one episode,
    the prey last; compiled with ``hunting_env.model.compiled.njit`` for the compiled step."""
    random_turns: bool
    """Whether the random-turn process adds its piecewise-constant turn rate."""


_REGISTRY: list[PreyBehaviour] = [
    PreyBehaviour("straight", no_turn, no_turn_one, False),  # paper case A
    PreyBehaviour("reactive", reactive_turn_rate, reactive_turn_rate_one, False),  # case B
    PreyBehaviour("reactive_noisy", reactive_turn_rate, reactive_turn_rate_one, True),
    PreyBehaviour("random", no_turn, no_turn_one, True),
]
BUILT_IN = tuple(_REGISTRY)
"""The behaviours the package ships, in the order of their integer codes."""

AGENT = "agent"
"""The ``prey_mode`` that makes the prey an agent: it steers by the turn rate it is given
(``prey_0`` in the PettingZoo environment, ``prey_actions`` in the batched core)."""
AGENT_CODE = -1
"""The behaviour code of an episode whose prey is an agent (no position in the registry)."""

PREY_ACTIONS = ("turn", "turn_and_speed")
"""What an agent prey controls (``HuntingConfig.prey_action``): ``turn``, its turn rate at the
constant ``prey_speed`` (the paper's prey); ``turn_and_speed``, its acceleration and its turn
rate, its speed within ``[0, prey_v_max]``."""
TURN_AND_SPEED = "turn_and_speed"


def prey_action_size(prey_action: str) -> int:
    """The length of an agent prey's action: 1 (turn rate) or 2 (acceleration, turn rate)."""
    return 2 if prey_action == TURN_AND_SPEED else 1


RESERVED_NAMES = frozenset({"mixed", AGENT})
"""Names that select something other than one behaviour (``mixed`` draws one per episode;
``agent`` hands the steering to a policy)."""


def prey_behaviours() -> tuple[PreyBehaviour, ...]:
    """The registered behaviours; an episode's behaviour code is its position here."""
    return tuple(_REGISTRY)


def prey_behaviour_names() -> tuple[str, ...]:
    """The names of :func:`prey_behaviours`, in the order of their codes."""
    return tuple(behaviour.name for behaviour in _REGISTRY)


def register_prey_behaviour(
    name: str,
    turn_rate: Callable[[np.ndarray, np.ndarray, float], np.ndarray],
    turn_rate_one: Callable[..., float],
    *,
    random_turns: bool = False,
) -> int:
    """Add a behaviour that ``HuntingConfig(prey_mode=name)`` selects and ``mixed`` draws;
    returns its integer code.

    ``turn_rate`` and ``turn_rate_one`` are the numpy and the scalar form of its turn rate (see
    :class:`PreyBehaviour`); decorate the scalar form with ``hunting_env.model.compiled.njit`` so
    that the compiled backend can call it. Episodes already running keep their codes; the compiled
    step is rebuilt for the new registry on its next use (a few seconds, uncached).
    """
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"prey behaviour name {name!r} is invalid; allowed: a Python identifier")
    if name in RESERVED_NAMES or name in prey_behaviour_names():
        taken = sorted(RESERVED_NAMES | set(prey_behaviour_names()))
        raise ValueError(f"prey behaviour {name!r} exists already; taken: {taken}")
    for label, law in (("turn_rate", turn_rate), ("turn_rate_one", turn_rate_one)):
        if not callable(law):
            raise TypeError(f"{label} of prey behaviour {name!r} must be callable")
    if is_compiled_available() and not hasattr(turn_rate_one, "py_func"):
        # the compiled step calls it from inside numba, which cannot call plain Python
        raise TypeError(
            f"turn_rate_one of prey behaviour {name!r} is a plain Python function; decorate it "
            "with hunting_env.model.compiled.njit so that the compiled backend can call it"
        )
    _REGISTRY.append(PreyBehaviour(name, turn_rate, turn_rate_one, bool(random_turns)))
    _changed()
    return len(_REGISTRY) - 1


def unregister_prey_behaviour(name: str) -> None:
    """Remove a behaviour added by :func:`register_prey_behaviour` (the built-in ones stay).
    The codes of behaviours registered after it move down by one."""
    if name in (behaviour.name for behaviour in BUILT_IN):
        raise ValueError(f"prey behaviour {name!r} is built in and cannot be removed")
    names = prey_behaviour_names()
    if name not in names:
        raise ValueError(f"no prey behaviour {name!r}; registered: {list(names)}")
    del _REGISTRY[names.index(name)]
    _changed()


_version = [0]


def _changed() -> None:
    _version[0] += 1


def check_behaviours_still_registered(known: tuple[str, ...]) -> None:
    """``RuntimeError`` where the behaviours ``known`` (the names of the registry when an
    environment was configured, in code order) no longer hold those codes: one was
    unregistered while the environment ran, so its episodes' codes mean nothing, or another."""
    names = prey_behaviour_names()
    if names[: len(known)] != known:
        gone = [name for name in known if name not in names] or list(known)
        raise RuntimeError(
            f"prey behaviour(s) {gone} were unregistered while this environment ran; its "
            "episodes' behaviour codes no longer name them: register them again, or make a "
            "new environment"
        )


class RegistryWatch:
    """The registry's behaviour names when a batch of ``prey_mode`` was configured, checked
    again (:meth:`check`, a cheap integer test while the registry is unchanged) before the
    batch steps or resets: its episodes' codes must still name the same behaviours."""

    def __init__(self, prey_mode: str) -> None:
        self.prey_mode = prey_mode
        self.names: tuple[str, ...] = ()
        self._check_now()

    def check(self) -> None:
        """``RuntimeError`` where a behaviour the batch uses was unregistered since."""
        if _version[0] != self.version:
            self._check_now()

    def _check_now(self) -> None:
        if self.prey_mode not in PREY_MODES:  # unregistered since the config was made
            check_behaviours_still_registered((self.prey_mode,))
        check_behaviours_still_registered(self.names)
        self.version, self.names = _version[0], prey_behaviour_names()


def is_compiled_available() -> bool:
    """Whether numba is installed, so that registered scalar laws must be compiled."""
    from hunting_env.model.compiled import AVAILABLE

    return AVAILABLE


def registry_version() -> int:
    """A number that changes whenever the registry does (what compiled steps are keyed on)."""
    return _version[0]


class _PreyModes(Sequence):
    """The values ``prey_mode`` allows, read from the prey registry each time."""

    def _names(self) -> tuple[str, ...]:
        return (*prey_behaviour_names(), *sorted(RESERVED_NAMES))

    def __getitem__(self, index):
        return self._names()[index]

    def __len__(self) -> int:
        return len(self._names())

    # Sequence's own would rebuild the names once per item
    def __iter__(self):
        return iter(self._names())

    def __contains__(self, name) -> bool:
        return name in self._names()

    def __repr__(self) -> str:
        return repr(self._names())


PREY_MODES: Sequence[str] = _PreyModes()
"""Prey behaviours: those registered here (built in: ``straight``,
``reactive`` as in eq. 26, ``reactive_noisy`` with random turn disturbances, ``random`` turns;
more with ``prey.register_prey_behaviour``) and ``mixed`` (one of them drawn uniformly per
episode). A live view: it lists what is registered when it is read."""


def random_turn_codes(behaviours: tuple[PreyBehaviour, ...] | None = None) -> tuple[int, ...]:
    """The codes of the behaviours that the random-turn process drives."""
    behaviours = prey_behaviours() if behaviours is None else behaviours
    return tuple(code for code, behaviour in enumerate(behaviours) if behaviour.random_turns)


def modes_in(mode: np.ndarray) -> frozenset[int]:
    """The behaviour codes that occur in ``mode (B,)``, :data:`AGENT_CODE` included."""
    mode = np.asarray(mode, dtype=np.int64)
    scripted = mode >= 0
    counts = np.bincount(mode[scripted], minlength=len(_REGISTRY))
    codes = np.flatnonzero(counts).tolist()
    return frozenset(codes if scripted.all() else [*codes, AGENT_CODE])


def prey_turn_rate(
    pursuers: np.ndarray,
    prey: np.ndarray,
    mode: np.ndarray,
    random_turn: np.ndarray,
    k_omega: float,
    omega_max: float,
    uses: frozenset[int],
    agent_turn: np.ndarray | None = None,
) -> np.ndarray:
    """The prey's turn rate ``(B,)`` for per-episode behaviour codes ``mode (B,)``.

    ``uses`` is the set of behaviour codes that can occur: each law is evaluated once, for the
    behaviours that use it, so that a batch of straight runners does not pay for eq. 26.
    ``agent_turn (B,)`` is the turn rate of the episodes whose prey is an agent
    (:data:`AGENT_CODE`), bounded like the others.
    """
    behaviours = prey_behaviours()
    omega = np.zeros(prey.shape[:-1])
    if AGENT_CODE in uses:
        omega = np.where(mode == AGENT_CODE, agent_turn, omega)
    laws: dict[Callable, list[int]] = {}
    for code in sorted(uses):
        if code != AGENT_CODE and behaviours[code].turn_rate is not no_turn:
            laws.setdefault(behaviours[code].turn_rate, []).append(code)
    for law, codes in laws.items():
        omega = np.where(np.isin(mode, codes), law(pursuers, prey, k_omega), omega)
    turning = [code for code in uses if code != AGENT_CODE and behaviours[code].random_turns]
    if turning:
        omega = np.where(np.isin(mode, turning), omega + random_turn, omega)
    return np.clip(omega, -omega_max, omega_max)


# --- scalar forms, for the compiled step (core/compiled_step.py) ----------------------------------


def compile_prey_laws(behaviours: tuple[PreyBehaviour, ...]) -> tuple[Callable, Callable]:
    """The scalar forms of :func:`prey_turn_rate` and of the random-turn update for the
    behaviours ``behaviours``, coded by position:

    - ``prey_turn_rate_one(bodies, n, mode, random_turn, agent_turn, k_omega, omega_max)``,
      where ``agent_turn`` is the turn rate an agent prey (:data:`AGENT_CODE`) is given;
    - ``random_turn_one(turn, mode, key, step, switch_probability, turn_rate)``, which takes
      its uniforms from the episode's noise key and step (streams 0 and 1, as
      ``sim.transition`` draws them).
    """
    own_turn_rate = _dispatch(tuple(behaviour.turn_rate_one for behaviour in behaviours))
    turning = tuple(behaviour.random_turns for behaviour in behaviours)

    @uncached
    def random_turn_one(turn, mode, key, step, switch_probability, turn_rate):
        if mode >= 0 and turning[mode]:
            if counter_uniform_one(key, step, 0) < switch_probability:
                return turn_rate * (2.0 * counter_uniform_one(key, step, 1) - 1.0)
        return turn

    @uncached
    def prey_turn_rate_one(bodies, n, mode, random_turn, agent_turn, k_omega, omega_max):
        if mode == AGENT_CODE:
            return clip_one(agent_turn, -omega_max, omega_max)
        omega = own_turn_rate(mode, bodies, n, k_omega)
        if turning[mode]:
            omega = omega + random_turn
        return clip_one(omega, -omega_max, omega_max)

    return prey_turn_rate_one, random_turn_one


def uncached(function: Callable) -> Callable:
    """:func:`~hunting_env.model.compiled.njit` without the disk cache, for the functions built here
    at run time."""
    return njit(function, cache=False)


def _dispatch(laws: tuple[Callable, ...], first: int = 0) -> Callable:
    """``law(mode, bodies, n, k_omega)`` that calls ``laws[mode - first]``: a chain of
    comparisons, since compiled code cannot index a tuple of different functions."""
    law = laws[0]
    if len(laws) == 1:

        @uncached
        def last(mode, bodies, n, k_omega):
            return law(bodies, n, k_omega)

        return last
    rest = _dispatch(laws[1:], first + 1)

    @uncached
    def dispatch(mode, bodies, n, k_omega):
        if mode == first:
            return law(bodies, n, k_omega)
        return rest(mode, bodies, n, k_omega)

    return dispatch


# The scalar forms for the built-in behaviours, which the cached compiled step calls.
prey_turn_rate_one, random_turn_one = compile_prey_laws(BUILT_IN)
