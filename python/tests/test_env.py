"""`GliderRange-v0`: gymnasium's checker passes on both action variants; a vector
environment steps; `reset(seed=...)` draws the same ocean and the same actions give the
same rewards; train and test oceans stay apart; an episode's rewards add up to its scored
skill (less the penalty when unrecovered); an episode driven by the learned policy's
answers is that planner's run, fingerprint for fingerprint; the session under it refuses a
replacement on land as the protocol does (an event, not an error) and a malformed answer
with the protocol's error."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import glider_range as gr
from glider_range import policy
from glider_range.env import GliderRangeEnv


@pytest.mark.parametrize("action", ["continuous", "discrete"])
def test_gymnasiums_checker_passes(action: str) -> None:
    env = gym.make("GliderRange-v0", action=action)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (policy.SIZE,)


def episode(env: GliderRangeEnv, actions, **reset) -> tuple[list[float], dict]:
    obs, info = env.reset(**reset)
    rewards, k, done = [], 0, False
    while not done:
        a = actions(obs, k)
        obs, r, done, truncated, info = env.step(a)
        assert not truncated and env.observation_space.contains(obs)
        rewards.append(r)
        k += 1
    return rewards, info


def test_a_seed_draws_the_same_ocean_and_the_same_actions_the_same_rewards() -> None:
    env = GliderRangeEnv()
    _, a = env.reset(seed=11)
    _, b = env.reset(seed=11)
    _, c = env.reset(seed=12)
    assert (a["family"], a["ocean_seed"]) == (b["family"], b["ocean_seed"]) != (c["family"], c["ocean_seed"])
    assert a["ocean_seed"] >= 1001, "training oceans lie above the benchmark's seeds"
    rng = np.random.default_rng(5)
    moves = rng.uniform(-1, 1, (200, 2)).astype(np.float32)
    first, i1 = episode(env, lambda obs, k: moves[k], seed=11)
    again, i2 = episode(env, lambda obs, k: moves[k], seed=11)
    assert first == again and i1["fingerprint"] == i2["fingerprint"]
    assert len(first) > 10, "one step per surfacing"
    penalty = 0.0 if i1["recovered"] else 1.0
    skill = i1["result"].metrics["skill"]
    # The scored mission is a `Result` of the ocean it flew, as `gr.run` gives.
    ocean = gr.Episode.family(i1["family"], i1["ocean_seed"])
    assert i1["result"].fingerprint == i1["fingerprint"] and i1["result"].episode.digest == ocean.digest
    assert sum(first) == pytest.approx(skill - penalty, abs=1e-12)


def test_train_and_test_oceans_stay_apart() -> None:
    test = GliderRangeEnv(split="test")
    for s in range(5):
        assert 1 <= test.reset(seed=s)[1]["ocean_seed"] <= 1000
    with pytest.raises(ValueError, match="belongs to the test split"):
        GliderRangeEnv().reset(options={"family": "csf-seeded", "ocean_seed": 7})
    for below in (0, -3):
        with pytest.raises(ValueError, match=f"ocean seed {below} is in neither split"):
            GliderRangeEnv().reset(options={"family": "csf-seeded", "ocean_seed": below})
    with pytest.raises(ValueError, match="belongs to the train split"):
        GliderRangeEnv(split="test").reset(options={"family": "csf-seeded", "ocean_seed": 1001})
    with pytest.raises(ValueError, match="unknown families"):
        GliderRangeEnv(families=["atlantis"])


@pytest.mark.parametrize("family,seed", [("csf-seeded", 3), ("dse-seeded", 8)])
def test_the_policys_answers_are_the_policys_run(family: str, seed: int) -> None:
    env = GliderRangeEnv(split="test", action="discrete", record_as=policy)
    rewards, info = episode(env, lambda obs, k: policy.best(obs), options={"family": family, "ocean_seed": seed})
    run = gr.run(gr.Episode.family(family, seed), planner=policy, seed=gr._native.planner_seed(seed))
    assert info["fingerprint"] == run.fingerprint
    assert sum(rewards) == pytest.approx(run.metrics["skill"] - (0.0 if run.metrics["recovered"] else 1.0), abs=1e-12)


def test_a_replacement_on_land_is_a_no_op_the_result_records() -> None:
    session = gr._native.Session(gr.Episode.builtin("csf"), 1, "fixed")
    view = json.loads(session.view_json())
    g = view["mission"]["fleet"][0]
    state = json.loads(session.start(json.dumps({"type": "plan", "plans": [{"glider_id": "g1", "waypoints": [g["recovery"]]}]})))
    before = session.skill()
    assert state["glider_id"] == "g1" and 0 < before < 1, "the first dive's observations improved the map"
    # CSF's northern edge is land.
    state = session.answer(json.dumps({"type": "replace", "waypoints": [{"lon_deg": -87.25, "lat_deg": 30.55}]}))
    with pytest.raises(gr.PlanError, match="`waypoints` is missing"):
        session.answer('{"type": "replace"}')
    while state is not None:
        state = session.answer('{"type": "keep"}')
    result = json.loads(session.result().files()["result.json"])
    (failed,) = [e for r in result["runs"] for e in r["events"] if e["event"] == "replan_failed"]
    assert "replacement refused" in failed["reason"] and "land" in failed["reason"], failed["reason"]
    assert result["metrics"]["recovered"], "the glider kept its waypoints and was recovered"
    assert session.skill() == result["metrics"]["skill"]
    with pytest.raises(gr.RunError, match="no surfacing to answer"):
        session.answer('{"type": "keep"}')


def test_a_vector_environment_steps() -> None:
    envs = gym.make_vec("GliderRange-v0", num_envs=3, vectorization_mode="sync", action="discrete")
    obs, info = envs.reset(seed=[1, 2, 3])
    assert obs.shape == (3, policy.SIZE)
    done = np.zeros(3, bool)
    for _ in range(40):
        obs, r, term, trunc, info = envs.step(np.array([policy.best(o) for o in obs]))
        done |= term
    assert done.all(), "every mission ended within 40 surfacings"
    envs.close()


def test_one_family_as_a_string_and_actions_that_are_no_action_are_refused() -> None:
    assert GliderRangeEnv(families="dse-seeded").families == ["dse-seeded"]
    env = GliderRangeEnv(families="csf-seeded")
    env.reset(seed=1)
    with pytest.raises(ValueError, match="is not finite"):
        env.step(np.array([np.nan, 0.5]))
    discrete = GliderRangeEnv(families="csf-seeded", action="discrete")
    discrete.reset(seed=1)
    for bad in (3.7, float("nan")):
        with pytest.raises(ValueError, match="is outside Discrete"):
            discrete.step(bad)
