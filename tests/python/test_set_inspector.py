"""The Python module (`import set_inspector`, python/set_inspector_module.cpp), run by ctest as
Python.Pytest with Debian's /usr/bin/python3 and PYTHONPATH=build/python."""
import os
import subprocess

import numpy as np
import pytest

import set_inspector as si

OFFSET = np.array([0.01, -0.02, 0.03, 0.005])  # h, vx, vy, vz


def run_episode(episode):
    episode.reset()
    ticks = []
    while True:
        tick, reward, terminated, truncated, info = episode.step()
        assert reward == 0.0 and truncated is False
        if tick is not None:
            ticks.append(tick)
        if terminated:
            return ticks


class Around:
    """An estimator built on an episode's truth: the truth plus a known offset (the test's noise)."""

    episode = None

    def __init__(self, offset):
        self.offset = offset

    def update(self, o, imu):
        assert o.shape == (47,) and imu["gyro"].shape[1] == 3 and imu["stance_phase"].shape == (4,)
        return Around.episode.truth() + self.offset


si.register_estimator("pytest-noisy", lambda: Around(OFFSET), "truth plus a known offset")
si.register_estimator("pytest-truth", lambda: Around(np.zeros(4)), "the truth, from Python")


def test_an_episode_stepped_from_python_is_the_trial_eval_runs():
    names = ["truth", "kf", "none"]
    ticks = run_episode(si.Episode("walk", names, driver="truth", seed=7, index=1))
    result = si.run_scenario("walk", names, drivers=["truth"], trials=2, seed=7, trace=True, trace_trial=1)
    trace = result["traces"]["truth"]
    assert len(ticks) == len(trace["time"]) > 500
    assert np.array_equal(np.array([t["truth"] for t in ticks]), trace["truth"])  # bit for bit
    assert np.array_equal(np.array([t["estimates"]["kf"] for t in ticks]), trace["estimates"]["kf"])


def test_a_python_estimator_shows_its_noise_as_its_shadow_error():
    episode = si.Episode("walk", ["truth", "pytest-noisy"], driver="truth", seed=3)
    Around.episode = episode
    ticks = run_episode(episode)
    error = np.array([t["estimates"]["pytest-noisy"] - t["truth"] for t in ticks])
    rmse = np.sqrt((error ** 2).mean(axis=0))
    assert np.allclose(rmse, np.abs(OFFSET), atol=1e-12), rmse


def test_a_python_estimator_drives_the_policy():
    # Driving with the truth read from Python gives the truth-driven trial, to the bit.
    by_truth = run_episode(si.Episode("jump", ["truth"], seed=5))
    episode = si.Episode("jump", ["truth", "pytest-truth"], driver="pytest-truth", seed=5)
    Around.episode = episode
    by_python = run_episode(episode)
    assert np.array_equal(np.array([t["truth"] for t in by_truth]), np.array([t["truth"] for t in by_python]))


def test_requests_pushes_and_reset_behave_as_from_the_cli():
    episode = si.Episode("walk", ["truth"], seed=2)
    episode.reset()
    for _ in range(100):  # 2 s: standing up
        episode.step()
    assert episode.command(vx=0.5)["outcome"] == "applied"
    clamped = episode.command(vx=2.0, yaw_rate=2.0)  # too sharp a turn at that speed
    assert clamped["outcome"] == "clamped" and "yaw_rate clamped" in clamped["reason"]
    with pytest.raises(ValueError, match="vx: 9 is outside"):
        episode.command(vx=9.0)
    episode.command(vx=0.5)
    assert episode.skill("jump", height=0.3)["outcome"] == "applied"
    again = episode.skill("jump", height=0.3)
    assert again["outcome"] == "refused" and again["reason"]
    assert episode.push(dv=0.5, direction="left")["outcome"] == "applied"
    with pytest.raises(ValueError, match="height"):
        episode.skill("jump", height=5.0)
    episode.reset()
    assert episode.time() == 0.0


def test_errors_raise_with_the_projects_message():
    with pytest.raises(Exception, match="unknown estimator 'nope'"):
        si.Episode("walk", ["truth", "nope"])
    with pytest.raises(Exception, match="not among the estimators"):
        si.Episode("walk", ["truth"], driver="kf")
    with pytest.raises(Exception, match="no-such-scenario"):
        si.Episode("no-such-scenario", ["truth"])
    with pytest.raises(Exception, match="reset"):
        si.Episode("walk", ["truth"]).step()
    with pytest.raises(Exception, match="trials"):
        si.run_scenario("walk", ["truth"], trials=0)
    with pytest.raises(Exception, match="not found"):
        si.load_dataset("/no/such/dataset")
    with pytest.raises(Exception, match="already registered"):
        si.register_estimator("kf", lambda: None)


def test_load_dataset_maps_the_arrays_collect_wrote(tmp_path):
    binary = os.environ["SET_INSPECTOR"]
    subprocess.run([binary, "collect", "--task", "walk", "--episodes", "2", "--seed", "4", "--out",
                    str(tmp_path / "data"), "--quiet"], check=True, capture_output=True)
    data = si.load_dataset(str(tmp_path / "data"))
    assert isinstance(data["obs"], np.memmap) and data["obs"].shape[1] == 47 and data["obs"].dtype == np.float32
    assert data["priv"].shape == (data["obs"].shape[0], 4)
    assert data["episode_start"][0] == 0 and len(data["episode_start"]) == 2
    assert data["meta"]["obs_dim"] == 47


class Constant:
    def update(self, o, imu):
        return (0.25, 0.0, 0.0, 0.0)


si.register_estimator("pytest-constant", Constant)


def test_python_estimators_run_in_the_trials_worker_threads():
    # The trials run on two C++ threads that each call the Python estimator: run_scenario must have
    # released the GIL for them to take it (holding it would hang here until ctest's limit).
    result = si.run_scenario("walk", ["truth", "pytest-constant"], drivers=["truth"], trials=2, seed=1, threads=2)
    shadow = result["runs"][0]["shadow_rmse"]["pytest-constant"]
    assert shadow["vx"] > 0 and np.isfinite(shadow["h"])
