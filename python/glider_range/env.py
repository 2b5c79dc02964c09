"""``GliderRange-v0``: the range as a Gymnasium environment, registered by ``import
glider_range`` when gymnasium is installed.

One step is one decision of one glider: at its deployment (the reset's observation) and
then at each of its scheduled surfacings, the agent picks where it goes next; the engine
flies the dive segment (the real, current-advected flight, paused between steps in its own
thread, :class:`glider_range._glider_range.Session`) and the evaluator adds the dive's
observations to the map. A mission is one episode; it ends when the glider is recovered or
the horizon is reached (``terminated``; nothing truncates).

Observation
    ``Box(-10, 10, (52,), float32)``: :func:`glider_range.policy.observe`, what the sealed
    view and the surfacing message say near the glider (value and own coverage ahead, open
    water, the way home, the reported current, along each of eight headings) and its time
    left, slack, distance home and observations so far. The module doc of
    :mod:`glider_range.policy` gives the layout. Nothing of the hidden reference is in it.

Action
    ``action="continuous"`` (the default): ``Box(-1, 1, (2,))``, the next waypoint's offset
    (east, north) from the glider's fix in units of :data:`~glider_range.policy.REACH_DIVES`
    dives' travel; an offset shorter than 0.05 keeps the waypoints as they are.
    ``action="discrete"``: ``Discrete(9)``, the leg along heading 0..7 (north, north-east,
    …, clockwise, :func:`glider_range.policy.waypoint`) or 8, keep. Dive depth is the
    mission's dive policy (the protocol re-tasks waypoints only). A waypoint the range
    refuses (on land, a leg across land) is a no-op: the glider keeps its waypoints and
    the result records a ``replan_failed`` event; ``info["leg_open"]`` says whether the
    leg stayed in open water by the view's cell classes. With ``auto_home`` (the default),
    from the surfacing where :func:`glider_range.policy.must_home` says so on, the
    environment overrides the action: the glider heads home, and each later step flies
    one more dive toward it (``info["homing"]``).

Reward
    The change in the reconstruction skill S_rec after each step: the evaluator's map from
    every accepted observation so far against the hidden reference, before and after the
    step's dives; the last step's ends at the scored mission's skill, so an episode's
    rewards add up to its S_rec. An unrecovered glider costs ``unrecovered_penalty``
    (default 1). The reference is read only by the evaluator inside the session, as a
    training signal: a policy never sees it, and train and test oceans are kept apart.

Oceans
    ``reset(seed=...)`` draws a family from ``families`` (default ``csf-seeded`` and
    ``dse-seeded``: the OSSE generators over CSF and DSE geometry; any of
    :func:`glider_range.families`) and an ocean seed from the ``split``: ``"train"`` draws
    ocean seeds from 1001 up, ``"test"`` from 1..1000, which holds the benchmark's seeds
    (``glider-range bench`` uses 1..30), so a policy trained on ``"train"`` never met the
    oceans it is evaluated on. ``options={"family": F, "ocean_seed": S}`` picks one. Built
    oceans and their views are kept (``cache`` of them, least recently used first out).
"""

from __future__ import annotations

import copy
import json
import math
from collections import OrderedDict
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _glider_range as _native
from . import policy

TRAIN_FIRST_SEED = 1001
TEST_SEEDS = range(1, 1001)


class GliderRangeEnv(gym.Env):
    """One glider's mission, decided surfacing by surfacing (the module doc)."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        families: tuple[str, ...] | list[str] = ("csf-seeded", "dse-seeded"),
        split: str = "train",
        action: str = "continuous",
        dive: str | None = "fixed",
        auto_home: bool = True,
        unrecovered_penalty: float = 1.0,
        cache: int = 32,
        record_as: Any = None,
    ) -> None:
        if split not in ("train", "test"):
            raise ValueError(f"split is {split!r}; use 'train' or 'test'")
        if action not in ("continuous", "discrete"):
            raise ValueError(f"action is {action!r}; use 'continuous' or 'discrete'")
        known = set(_native.family_ids())
        families = [families] if isinstance(families, str) else list(families)  # one family as a string
        unknown = [f for f in families if f not in known]
        if unknown or not families:
            raise ValueError(f"unknown families {unknown}; use any of {sorted(known)}")
        self.families = list(families)
        self.split, self.action_kind, self.dive = split, action, dive
        self.auto_home, self.unrecovered_penalty = auto_home, float(unrecovered_penalty)
        self.observation_space = spaces.Box(-10.0, 10.0, (policy.SIZE,), np.float32)
        self.action_space = (
            spaces.Box(-1.0, 1.0, (2,), np.float32) if action == "continuous" else spaces.Discrete(policy.HEADINGS + 1)
        )
        self._oceans: OrderedDict[tuple[str, int], tuple[Any, Any]] = OrderedDict()
        self._cache = max(1, cache)
        self._session: Any = None
        # Who the plan says planned it: a Python planner's name, version and code (its
        # run then has that planner's fingerprint when the actions are its answers).
        if record_as is None:
            self._record: tuple[str, str, list[str]] = ("glider-range-gym", "1", [])
        else:
            from ._planner import Adapter

            a = Adapter(record_as)
            self._record = (a.name, a.version, a.code)

    def _ocean(self, family: str, seed: int) -> tuple[Any, Any]:
        key = (family, seed)
        if key in self._oceans:
            self._oceans.move_to_end(key)
            return self._oceans[key]
        episode = _native.Episode.family(family, seed)
        view = json.loads(_native.Session(episode, 1, self.dive).view_json())
        if len(view["mission"]["fleet"]) != 1:
            raise ValueError(f"{family} ocean {seed} has a fleet of {len(view['mission']['fleet'])}; GliderRange-v0 flies one glider")
        self._oceans[key] = (episode, policy.Chart(view))
        while len(self._oceans) > self._cache:
            self._oceans.popitem(last=False)
        return self._oceans[key]

    def _draw(self, options: dict[str, Any] | None) -> tuple[str, int]:
        o = options or {}
        family = o.get("family") or self.families[int(self.np_random.integers(len(self.families)))]
        if "ocean_seed" in o:
            seed = int(o["ocean_seed"])
        elif self.split == "train":
            seed = TRAIN_FIRST_SEED + int(self.np_random.integers(2**31))
        else:
            seed = int(self.np_random.integers(TEST_SEEDS.start, TEST_SEEDS.stop))
        split = "test" if seed in TEST_SEEDS else "train" if seed >= TRAIN_FIRST_SEED else None
        if split != self.split:
            where = f"belongs to the {split} split" if split else "is in neither split"
            raise ValueError(
                f"ocean seed {seed} {where}, not {self.split!r}: the test split is seeds "
                f"{TEST_SEEDS.start}–{TEST_SEEDS.stop - 1} (the benchmark's), the train split {TRAIN_FIRST_SEED} and above"
            )
        return family, seed

    def _obs(self) -> np.ndarray:
        return np.clip(np.asarray(policy.observe(self._chart, self._state), np.float32), -10.0, 10.0)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.family, self.ocean_seed = self._draw(options)
        self._episode, self._chart = self._ocean(self.family, self.ocean_seed)
        self._session = _native.Session(self._episode, _native.planner_seed(self.ocean_seed), self.dive)
        self._state = policy.start_state(self._chart)
        self._started, self._skill, self._homing = False, 0.0, False
        return self._obs(), {"family": self.family, "ocean_seed": self.ocean_seed, "time_left_s": self._state["time_left_s"]}

    def _answer(self, action: Any) -> tuple[str, bool]:
        """The protocol's answer for ``action``, and whether its leg stays in open water."""
        if self.action_kind == "discrete":
            # A whole number only: 3.7 is not a heading (int() would fly it as 3).
            f = float(action)
            a = int(f) if math.isfinite(f) and f == int(f) else -1
            if not 0 <= a <= policy.HEADINGS:
                raise ValueError(f"action {action!r} is outside Discrete({policy.HEADINGS + 1})")
            if a == policy.HEADINGS:
                return json.dumps({"type": "keep"}), True
            w = policy.waypoint(self._chart, self._state, a)
        else:
            raw = np.asarray(action, np.float64).reshape(2)
            if not np.all(np.isfinite(raw)):
                raise ValueError(f"action {action!r} is not finite: Box(-1, 1, (2,)) takes two numbers")
            east, north = (float(x) for x in np.clip(raw, -1.0, 1.0))
            if math.hypot(east, north) < 0.05:
                return json.dumps({"type": "keep"}), True
            lon, lat = self._state["fix"]["lon_deg"], self._state["fix"]["lat_deg"]
            lon, lat = policy._offset(lon, lat, east * self._chart.reach_m, north * self._chart.reach_m)
            w = {"lon_deg": round(lon, 7), "lat_deg": round(lat, 7)}
        here = (self._state["fix"]["lon_deg"], self._state["fix"]["lat_deg"])
        return json.dumps({"type": "replace", "waypoints": [w]}), self._chart.leg_open(here, (w["lon_deg"], w["lat_deg"]))

    def step(self, action: Any):
        if self._session is None:
            raise RuntimeError("call reset() before step()")
        answer, leg_open = self._answer(action)
        homing = self._homing
        if self.auto_home and self._started and (homing or policy.must_home(self._chart, self._state)):
            # The action is overridden: home once, then fly on.
            answer = json.dumps({"type": "keep"}) if homing else json.dumps({"type": "replace", "waypoints": []})
            self._homing = leg_open = True
        if not self._started:
            self._started = True
            if answer == '{"type": "keep"}':
                # No first leg given: head for the recovery point.
                r = self._chart.recovery
                answer = json.dumps({"type": "replace", "waypoints": [{"lon_deg": r[0], "lat_deg": r[1]}]})
            plans = {"type": "plan", "plans": [{"glider_id": self._chart.glider_id, "waypoints": json.loads(answer)["waypoints"]}]}
            message = self._session.start(json.dumps(plans), *self._record)
        else:
            message = self._session.answer(answer)
        if message is not None:
            self._state = json.loads(message)
            if "forecast" in self._state:
                # A refreshed forecast replaces the planner's currents for this episode
                # (the cached chart stays the view's).
                self._chart = copy.copy(self._chart)
                self._chart.set_currents(self._state["forecast"]["currents"])
        skill = self._session.skill()
        skill = 0.0 if math.isnan(skill) else skill
        reward, self._skill = skill - self._skill, skill
        info: dict[str, Any] = {"skill": skill, "family": self.family, "ocean_seed": self.ocean_seed, "leg_open": leg_open, "homing": self._homing}
        terminated = message is None
        if terminated:
            # Imported here: the package imports this module before it defines `Result`.
            from . import Result

            result = Result(self._session.result(), self._episode)
            if not result.metrics["recovered"]:
                reward -= self.unrecovered_penalty
            info.update(fingerprint=result.fingerprint, recovered=result.metrics["recovered"], result=result)
            self._session = None
        return self._obs(), float(reward), terminated, False, info


def register() -> None:
    """Registers ``GliderRange-v0`` with gymnasium (``import glider_range`` does)."""
    if "GliderRange-v0" not in gym.registry:
        gym.register(id="GliderRange-v0", entry_point="glider_range.env:GliderRangeEnv")
