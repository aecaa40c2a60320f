"""The studies' readings of the paper's numbers: both friction and mass readings of the
workspace study, Fig. 4's convention, Fig. 5b's loop and its optima, Fig. 6's basins, and the report's
readings table, real-time section and carried-over sections."""

import concurrent.futures
import json
import math

import numpy as np
import pytest
from natmotion import pose_error
from natmotion.cli import main
from natmotion.report import write_report
from natmotion.studies import StudyConfig, run_tradeoff, run_uncertainty, run_workspace
from natmotion.studies.optimize import typical_trial
from natmotion.studies.self_motion import sweep, wrap_angle
from natmotion.studies.tradeoff import loop_minima, paper_change_pct

STATS = {"mean", "std", "median", "min", "max"}


@pytest.fixture(scope="module")
def threads():
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        yield pool


@pytest.fixture(scope="module")
def workspace(threads):
    return run_workspace(
        StudyConfig(trials=4, seed=5, method="kinematic", respect_joint_limits=False, beta=0.01),
        threads,
        progress=False,
    )


def test_workspace_readings_follow_from_the_optima(workspace):
    s = workspace.summary
    for key in (
        "friction_reduction_pct",
        "friction_measure_reduction_pct",
        "mass_reduction_pct",
        "mass_sqrt_reduction_pct",
    ):
        assert set(s[key]) >= STATS and s[key]["count"] == 4
    for r in workspace.rows:
        # c_f read straight from the optima's measure values [N^2] ...
        c_max, c_min = r["friction_max_c_friction"], r["friction_min_c_friction"]
        assert r["friction_measure_reduction_pct"] == pytest.approx(100 * (c_max - c_min) / c_max, rel=1e-12)
        # ... and from F = sqrt(c_f): 1 - (F_min / F_max)^2
        f = r["friction_reduction_pct"] / 100
        assert r["friction_measure_reduction_pct"] == pytest.approx(100 * (1 - (1 - f) ** 2), rel=1e-9, abs=1e-9)
        m = r["mass_reduction_pct"] / 100
        assert r["mass_sqrt_reduction_pct"] == pytest.approx(100 * (1 - math.sqrt(1 - m)), rel=1e-9, abs=1e-9)
        # squaring spreads a reduction out: c_f's is never below F's (both >= 0 at a max/min pair)
        assert r["friction_measure_reduction_pct"] >= r["friction_reduction_pct"] - 1e-9
    assert s["figure_pose"]["trial"] == typical_trial([r["mass_reduction_pct"] for r in workspace.rows])


def test_cli_writes_both_friction_readings(tmp_path):
    out = tmp_path / "ws"
    assert (
        main(
            [
                "study",
                "workspace",
                "--method",
                "kinematic",
                "--joint-limits",
                "ignore",
                "--beta",
                "0.01",
                "--trials",
                "3",
                "--workers",
                "1",
                "--no-plots",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["friction_reduction_pct"]) >= STATS and set(summary["friction_measure_reduction_pct"]) >= STATS
    header = (out / "trials.csv").read_text().splitlines()[0].split(",")
    assert {"friction_measure_reduction_pct", "mass_sqrt_reduction_pct"} <= set(header)


def test_typical_trial_is_nearest_the_median():
    assert typical_trial([5.0, 1.0, 3.2, 9.0, float("nan")]) == 2  # median of the finite values 4.1
    assert typical_trial([float("nan")] * 3) == 0


def test_fig4_convention_reaches_below_minus_100():
    assert paper_change_pct(2.0, 1.0) == pytest.approx(50.0)  # weighted twice the optimum: +50 %, at most 100
    assert paper_change_pct(1.0, 2.5) == pytest.approx(-150.0)  # weighted beats the optimum 2.5-fold: -150 %
    assert paper_change_pct(3.0, 3.0) == 0.0


def test_wrap_and_loop_minima():
    assert wrap_angle(1.5 * np.pi) == pytest.approx(-0.5 * np.pi)
    assert wrap_angle(-np.pi) == pytest.approx(np.pi) and wrap_angle(np.pi) == pytest.approx(np.pi)
    angles = np.linspace(0.0, 2 * np.pi, 401)  # closed: the last sample repeats the first
    minima = loop_minima(angles, np.cos(2 * angles) + 0.1 * np.sin(angles), closed=True)  # -0.9 and -1.1
    assert [m["angle_rad"] for m in minima] == pytest.approx([0.5 * np.pi, -0.5 * np.pi])
    assert [m["global"] for m in minima] == [False, True]
    assert minima[1]["value"] == pytest.approx(-1.1)
    open_minima = loop_minima(angles[50:150], np.cos(2 * angles[50:150]), closed=False)
    assert len(open_minima) == 1 and open_minima[0]["angle_rad"] == pytest.approx(0.5 * np.pi)
    assert not loop_minima(angles[:100], np.cos(2 * angles[:100]), closed=False)  # the end points do not count


def rotation_vector(r):
    """Axis times angle [rad] of a rotation matrix, from the one pose error (natmotion.pose_error)."""
    pose = np.eye(4)
    pose[:3, :3] = r
    return pose_error(np.eye(4), pose)[3:]


def test_rotation_vector_is_accurate_near_zero():
    angle, axis = 1e-10, np.array([0.0, 0.6, 0.8])
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    r = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    assert rotation_vector(r) == pytest.approx(angle * axis, rel=1e-6, abs=1e-20)
    r = np.eye(3) + np.sin(2.0) * k + (1 - np.cos(2.0)) * k @ k
    assert rotation_vector(r) == pytest.approx(2.0 * axis, rel=1e-12)


def test_self_motion_loop_closes_on_the_pose(lwr):
    q0 = np.array([0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1])
    data = sweep(lwr, q0, 2, samples=200)
    assert data["closed"]
    pose = lwr.forward_kinematics(q0)
    for q in data["q"][::20]:
        assert np.allclose(lwr.forward_kinematics(q), pose, atol=1e-9)
    # back at the start modulo 2 pi, within the closing distance (0.75 of a 0.02 rad step)
    turned = abs(np.unwrap(data["joint_value"])[-1] - data["joint_value"][0])
    assert min(turned, abs(turned - 2 * np.pi)) < 0.015


def test_tradeoff_sweep_and_fig4_rows(threads):
    result = run_tradeoff(StudyConfig(trials=4, seed=2, method="kinematic"), threads, progress=False, sweep_samples=121)
    s = result.summary
    for r in result.rows:
        pm, w = r["mass100_friction0_largest_mass"], r["mass50_friction50_largest_mass"]
        assert r["mass50_friction50_mass_change_pct"] == pytest.approx(100 * (w - pm) / w, rel=1e-12, abs=1e-12)
    w = s["sweep"]
    low, high = w["joint_range_rad"]
    assert low < 0 < high
    for key in ("mass_minima", "friction_minima"):
        assert w[key] and sum(m["global"] for m in w[key]) == 1
        assert all(-np.pi < m["angle_rad"] <= np.pi for m in w[key])
    # the loop's global minimum is its lowest sample, and no higher than the study's descent (a point of
    # the same loop) but for the sampling: 121 samples miss an optimum by about 1e-4 relative
    sweep_values = result.extra["sweep"]["det_lambda_v"]
    best = next(m for m in w["mass_minima"] if m["global"])["value"]
    assert best == pytest.approx(min(sweep_values)) == pytest.approx(w["det_lambda_v_range"][0])
    assert w["c_friction_range"][0] == pytest.approx(next(m for m in w["friction_minima"] if m["global"])["value"])
    assert best <= w["descents"]["mass_optimum"]["det_lambda_v"] * (1 + 1e-3)
    assert 0 <= w["pose_trial"] < 4 and w["pose_choice"]
    assert s["postures_figure"]["balanced_weighting"] == "mass50_friction50"


def test_uncertainty_basins(threads):
    config = StudyConfig(trials=3, seed=1, method="kinematic")
    result = run_uncertainty(config, poses=2, executor=threads, progress=False, kinds=("friction",))
    s = result.summary
    assert 0.0 <= s["friction_other_basin_fraction"] <= 1.0
    same, other = s["friction_increase_pct_same_basin"], s["friction_increase_pct_other_basin"]
    assert same["count"] + other["count"] == 6
    assert all(isinstance(r["same_basin"], bool) for r in result.rows)
    # an estimate indistinguishable from the truth ends where the truth does
    tiny = run_uncertainty(config, poses=2, executor=threads, progress=False, kinds=("friction",), relative_std=1e-9)
    assert tiny.summary["friction_other_basin_fraction"] == 0.0
    assert abs(tiny.summary["friction_increase_pct"]["max"]) < 1e-3


def test_report_readings_realtime_and_carry_over(tmp_path, workspace):
    results = tmp_path / "results"
    workspace.write(str(results / "workspace_ignore_limits_beta_small"), plots=False)
    bench = tmp_path / "latest.json"
    bench.write_text(
        json.dumps(
            {
                "machine": {
                    "cpu_model": "Test CPU",
                    "nproc": 2,
                    "date": "2026-12-01T10:00:00+00:00",
                    "kernel": "6.1",
                    "load_average": [0.1, 0.2, 0.3],
                },
                "step_active_zoh": {
                    "p50_us": 55.5,
                    "p99_us": 91.25,
                    "p999_us": 140.0,
                    "max_us": 950.0,
                    "calls": 100000,
                    "source": "cpp",
                },
                "step_dynamics_only": {
                    "p50_us": 30.0,
                    "p99_us": 44.0,
                    "p999_us": 60.0,
                    "calls": 100000,
                    "source": "cpp",
                },
                "step_against_peer": {
                    "steps": 50000,
                    "neighbour": "stress-ng --cache 1 pinned to CPU 0",
                    "quiet": [{"step_ratio": 0.875}, {"step_ratio": 0.9}, {"step_ratio": 0.95}],
                    "quiet_median": {"step_ratio": 0.9, "dynamics_ratio": 0.42, "step_p50_us": 11.26},
                    "neighbour_runs": [{"step_ratio": 1.25}],
                    "neighbour_runs_median": {"step_ratio": 1.25, "dynamics_ratio": 0.5, "step_p50_us": 15.5},
                },
            }
        )
    )
    out = tmp_path / "docs" / "results.md"
    out.parent.mkdir()
    out.write_text(
        "# Results\n\n## Simulated hands-on trials (Figs. 9-10, Table I)\n\n`natmotion trials run`\n\nKEEP THIS LINE\n"
    )
    write_report(str(results), str(out), str(bench))
    body = out.read_text()
    s = workspace.summary
    assert "## Readings of the paper's workspace numbers" in body
    row = next(line for line in body.splitlines() if line.startswith("| kinematic, limits ignored, beta 0.01 s/rad |"))
    for key in (
        "mass_reduction_pct",
        "mass_sqrt_reduction_pct",
        "friction_reduction_pct",
        "friction_measure_reduction_pct",
    ):
        assert f"{s[key]['mean']:.2f} ({s[key]['std']:.2f})" in row
    assert "were not changed to match" in body
    assert "Test CPU" in body and "55.5" in body and "950.0" in body and "over the paper's 800 us" in body
    assert "Not in the file: step_dynamics_only.max_us" in body
    assert "| quiet | 11.3 | 0.90 | 0.42 | 0.88, 0.90, 0.95 |" in body
    assert "| beside stress-ng --cache 1 pinned to CPU 0 | 15.5 | 1.25 | 0.50 | 1.25 |" in body
    assert "KEEP THIS LINE" in body and "Carried over from the previous report" in body
    write_report(str(results), str(out), str(bench))  # carrying over a carried-over section changes nothing
    assert out.read_text() == body
    write_report(str(results), str(out), str(tmp_path / "missing.json"), carry_over=False)
    body = out.read_text()
    assert "KEEP THIS LINE" not in body and "Not run yet." in body and "missing.json was not found" in body
