"""Campaigns on a process pool and on a Dask LocalCluster; resume after a kill; failures."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from rthmt_mj.campaign.runner import run_campaign
from rthmt_mj.campaign.spec import load_campaign
from rthmt_mj.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]


def _campaign(tmp_path, grid='"rig.carriage_mass_kg" = [10.0, 15.0]', seeds=2, duration=3):
    path = tmp_path / "c.toml"
    path.write_text(f'name = "t"\nscenario = "{ROOT / "rthmt_mj" / "scenarios" / "decay.toml"}"\n'
                    f'overrides = ["duration_s={duration}"]\nseeds = {seeds}\n'
                    'metrics = ["natural_period_s", "rest_position_m"]\n'
                    f'[grid]\n{grid}\n')
    return path


METRICS = ["metric:natural_period_s", "metric:rest_position_m"]


def test_dask_local_cluster_and_process_pool_give_the_same_table(tmp_path):
    from distributed import LocalCluster

    campaign = load_campaign(_campaign(tmp_path))
    pool_table, _, _ = run_campaign(campaign, tmp_path / "pool", workers=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        dask_table, _, _ = run_campaign(campaign, tmp_path / "dask",
                                     scheduler=cluster.scheduler_address)
    a, b = pd.read_parquet(pool_table), pd.read_parquet(dask_table)
    assert len(a) == len(b) == 4 and (a["status"] == "done").all()
    pd.testing.assert_frame_equal(a[["run_id", "seed", *METRICS]], b[["run_id", "seed", *METRICS]])
    # one swept key: no heat map; two seeds: distributions
    assert not (tmp_path / "pool" / "heatmap.png").exists()
    assert (tmp_path / "pool" / "distributions.png").exists()


def test_two_swept_keys_give_a_heat_map(tmp_path):
    spec = _campaign(tmp_path, grid='"rig.carriage_mass_kg" = [10.0, 15.0]\n'
                     '"rig.friction_kinetic_n" = [2.0, 3.4]', seeds=1, duration=2)
    run_campaign(load_campaign(spec), tmp_path / "h", workers=2)
    assert (tmp_path / "h" / "heatmap.png").stat().st_size > 5000


def test_killed_campaign_resumes_without_redoing_finished_runs(tmp_path):
    spec = _campaign(tmp_path, grid='"rig.carriage_mass_kg" = [10.0, 12.0, 15.0, 20.0]',
                     seeds=2, duration=4)
    out = tmp_path / "camp"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "sweep", str(spec), "--out",
                             str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        done = list(out.glob("runs/*/summary.json"))
        if len(done) >= 3:
            break
        time.sleep(0.1)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("runs/*/summary.json")}
    assert 3 <= len(finished) < 8
    table, rows, _ = run_campaign(load_campaign(spec), out)
    assert len(rows) == 8 and all(r["status"] == "done" for r in rows)
    reused = {r["run_id"] for r in rows if r["reused"]}
    assert reused == set(finished)
    for run_id, mtime in finished.items():
        assert (out / "runs" / run_id / "summary.json").stat().st_mtime_ns == mtime


def test_a_failing_run_is_recorded_and_the_campaign_goes_on(tmp_path):
    """A run that fails at run time (its valid but coarse 10 ms physics step lets a spring
    leave its range: found only by running it) is recorded and the others run; a value a
    scenario refuses is refused before any run starts instead
    (test_every_run_is_checked_before_the_first_starts)."""
    spec = _campaign(tmp_path, grid='"rig.physics_step_s" = [0.0005, 0.01, 0.0005]', seeds=1,
                     duration=0.5)
    spec.write_text(spec.read_text().replace('"duration_s=0.5"', '"duration_s=0.5", "cycle_s=0.01"'))
    table, rows, _ = run_campaign(load_campaign(spec), tmp_path / "c")
    status = [r["status"] for r in rows]
    assert status == ["done", "failed", "done"]
    assert "SpringRangeError" in rows[1]["error"]
    frame = pd.read_parquet(table)
    assert frame["error"].notna().sum() == 1


def test_bad_campaign_file_names_the_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('scenario = "x.toml"\nsweep = 3\n')
    with pytest.raises(ConfigError, match="key 'sweep'"):
        load_campaign(path)


def test_shipped_campaigns_load():
    for name in ("stability_map", "irregular_seeds"):
        campaign = load_campaign(ROOT / "rthmt_mj" / "scenarios" / "campaigns" / f"{name}.toml")
        assert campaign.runs
    assert len(load_campaign(ROOT / "rthmt_mj" / "scenarios" / "campaigns" / "stability_map.toml").runs) == 35
    assert len(load_campaign(ROOT / "rthmt_mj" / "scenarios" / "campaigns" / "irregular_seeds.toml").runs) == 20


def test_random_without_count_is_an_error(tmp_path):
    """Issue 19 item 7: a [random] table without `count` ran nothing without a word."""
    path = tmp_path / "c.toml"
    path.write_text(f'scenario = "{ROOT / "rthmt_mj" / "scenarios" / "decay.toml"}"\n[random]\n'
                    '"rig.friction_kinetic_n" = {uniform = [2.0, 4.0]}\n')
    with pytest.raises(ConfigError, match=r"key 'random.count': missing"):
        load_campaign(path)
    path.write_text(path.read_text().replace("[random]\n", "[random]\ncount = 3\n"))
    assert len(load_campaign(path).runs) == 3


@pytest.mark.parametrize("bad", ["\"abc\"", "-1.0"])
def test_every_run_is_checked_before_the_first_starts(tmp_path, bad):
    """A bad value anywhere in the grid (here the middle of three) is one refusal naming the
    run, the key and the value, before any run folder exists (issue 36)."""
    from rthmt_mj.cli import main

    path = tmp_path / "c.toml"
    path.write_text(f'name = "t"\nscenario = "{ROOT / "rthmt_mj" / "scenarios" / "decay.toml"}"\n'
                    'overrides = ["duration_s=0.5"]\nseeds = 1\nmetrics = ["outcome"]\n'
                    f'[grid]\n"rig.carriage_mass_kg" = [15.0, {bad}, 14.0]\n')
    with pytest.raises(ConfigError, match=r"run-0001.*rig\.carriage_mass_kg"):
        load_campaign(path)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out)]) == 2
    assert not out.exists() or not any(out.rglob("summary.json"))


def test_a_ctrl_c_python_swallowed_still_stops_the_campaign(tmp_path, monkeypatch):
    """A KeyboardInterrupt raised while a weakref callback or a __del__ runs (a figure freed in
    a run's report) is printed as "Exception ignored" and lost: the campaign must stop after
    the run in hand all the same, interrupted (found by the suite: a sweep ran to its end)."""
    from rthmt_mj.campaign import runner

    started = []

    def run_one(scenario, spec, run_dir, metrics):
        started.append(spec.run_id)
        try:  # the interrupt arrives where it is swallowed
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
        except KeyboardInterrupt:
            pass
        return {"run_id": spec.run_id, "status": "done", "error": None, "reused": False,
                "outcome": "completed", "trip_time_s": None, "metric:outcome": "completed"}

    monkeypatch.setattr(runner, "run_one", run_one)
    monkeypatch.setattr(runner, "write_table", lambda rows, path: path)
    monkeypatch.setattr("rthmt_mj.campaign.plots.campaign_plots", lambda *a: None)
    campaign = load_campaign(_campaign(tmp_path))
    assert len(campaign.runs) > 1
    _, rows, interrupted = run_campaign(campaign, tmp_path / "c")
    assert interrupted
    assert started == [campaign.runs[0].run_id] and len(rows) == 1
