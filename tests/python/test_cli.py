"""The installed ``natmotion`` console script, run as a subprocess."""

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import natmotion
import numpy as np
import pytest
from helpers import assert_close

Q = [0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1]
Q_NEGATIVE = [-0.5, 0.3, -0.2, -1.1, 0.4, -0.7, 0.2]
KEYS_MATRIX = {
    "mass_matrix": (7, 7),
    "jacobian": (6, 7),
    "lambda_v_inv": (3, 3),
    "lambda_w_inv": (3, 3),
    "lambda_v": (3, 3),
    "lambda_w": (3, 3),
    "dc_inverse_v": (7, 3),
    "dc_inverse_w": (7, 3),
}
KEYS_NUMBER = ["c_mass", "c_inertia", "c_friction_force", "c_friction_torque"]
KEYS_GRADIENT = ["grad_" + k for k in KEYS_NUMBER]


def script():
    """The console script installed next to this interpreter (the venv's bin), else on PATH."""
    candidate = Path(sys.executable).with_name("natmotion")
    if candidate.is_file():
        return str(candidate)
    found = shutil.which("natmotion")
    assert found, "the natmotion console script is not installed"
    return found


def run(*args):
    return subprocess.run([script(), *args], capture_output=True, text=True, timeout=60)


def q_text(q):
    return ",".join(repr(float(v)) for v in q)


def inspect_json(*args):
    result = run("inspect", *args, "--json")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1, "--json prints exactly one JSON object"
    return json.loads(lines[0])


def test_json_keys_and_shapes():
    data = inspect_json("--robot", "lwr4plus", "--q", q_text(Q))
    assert set(data) == set(KEYS_MATRIX) | set(KEYS_NUMBER) | set(KEYS_GRADIENT)
    for key, shape in KEYS_MATRIX.items():
        assert np.array(data[key]).shape == shape, key
    for key in KEYS_NUMBER:
        assert isinstance(data[key], float) and math.isfinite(data[key]), key
    for key in KEYS_GRADIENT:
        assert np.array(data[key]).shape == (7,), key


def check_against_api(data, robot, q, **measure_options):
    ops = robot.operational_space(q)
    for key, attr in [
        ("mass_matrix", "mass_matrix"),
        ("jacobian", "jacobian"),
        ("lambda_v_inv", "lambda_v_inv"),
        ("lambda_w_inv", "lambda_w_inv"),
        ("lambda_v", "lambda_v"),
        ("lambda_w", "lambda_w"),
        ("dc_inverse_v", "jv_bar"),
        ("dc_inverse_w", "jw_bar"),
    ]:
        assert_close(data[key], getattr(ops, attr), rtol=1e-14, what=key)
    measures = natmotion.standard_measures(robot, **measure_options)
    for key in KEYS_NUMBER:
        value, gradient = measures[key].value_and_gradient(q)
        assert data[key] == pytest.approx(value, rel=1e-14), key
        assert_close(data["grad_" + key], gradient, rtol=1e-14, what=key)


def test_json_agrees_with_the_python_api():
    data = inspect_json("--robot", "lwr4plus", "--q", q_text(Q))
    check_against_api(data, natmotion.models.lwr4plus(), Q)


def test_leading_minus_q():
    robot = natmotion.models.lwr4plus()
    separate = inspect_json("--robot", "lwr4plus", "--q", q_text(Q_NEGATIVE))
    check_against_api(separate, robot, Q_NEGATIVE)
    attached = inspect_json("--robot", "lwr4plus", f"--q={q_text(Q_NEGATIVE)}")
    assert attached == separate
    first = inspect_json("--q", "-0.5,0.3,-0.2,-1.1,0.4,-0.7,0.2", "--robot", "lwr4plus")
    assert first == separate


def test_friction_options():
    robot = natmotion.models.lwr4plus()
    data = inspect_json(
        "--robot",
        "lwr4plus",
        "--q",
        q_text(Q),
        "--beta",
        "0.01",
        "--tau-max",
        "2.5",
        "--speed",
        "0.1",
        "--angular-speed",
        "0.2",
    )
    check_against_api(data, robot, Q, beta=0.01, tau_max=2.5, speed=0.1, angular_speed=0.2)
    default = inspect_json("--robot", "lwr4plus", "--q", q_text(Q))
    assert data["c_friction_force"] != pytest.approx(default["c_friction_force"], rel=1e-3)
    assert data["c_mass"] == default["c_mass"]


def test_urdf_with_explicit_links_matches_robot(lwr_path):
    by_name = inspect_json("--robot", "lwr4plus", "--q", q_text(Q))
    explicit = inspect_json("--urdf", str(lwr_path), "--base", "lwr_link_0", "--tip", "lwr_link_7", "--q", q_text(Q))
    implicit = inspect_json("--urdf", str(lwr_path), "--q", q_text(Q))
    assert explicit == by_name and implicit == by_name


def test_sub_chain_via_tip(lwr_path):
    data = inspect_json("--urdf", str(lwr_path), "--tip", "lwr_link_6", "--q", "0.1,0.2,0.3,0.4,0.5,0.6")
    robot = natmotion.Robot.from_urdf(lwr_path, tip="lwr_link_6")
    check_against_api(data, robot, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert np.array(data["jacobian"]).shape == (6, 6)


def test_text_table():
    result = run("inspect", "--robot", "lwr4plus", "--q", q_text(Q_NEGATIVE))
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    out = result.stdout
    robot = natmotion.models.lwr4plus()
    for name in robot.joint_names:
        assert name in out
    for key, unit in [
        ("c_mass", "kg^-3"),
        ("c_inertia", "(kg m^2)^-3"),
        ("c_friction_force", "N^2"),
        ("c_friction_torque", "(Nm)^2"),
    ]:
        line = next(line for line in out.splitlines() if line.startswith(key + " "))
        assert unit in line, line
    assert "effective mass along the principal axes" in out
    assert "{" not in out  # not JSON
    # The printed masses are 1 / eigenvalues of Lambda_v^-1.
    masses = np.sort(1.0 / np.linalg.eigvalsh(robot.operational_space(Q_NEGATIVE).lambda_v_inv))[::-1]
    start = out.splitlines().index(next(line for line in out.splitlines() if line.startswith("effective mass")))
    printed = [float(out.splitlines()[start + 1 + i].split()[0]) for i in range(3)]
    assert_close(printed, masses, rtol=1e-3)
    # Joint values are echoed in rad.
    assert "-0.5000" in out


def test_help_and_version():
    assert run("--help").returncode == 0
    result = run("inspect", "--help")
    assert result.returncode == 0 and "--angular-speed" in result.stdout
    version = run("--version")
    assert version.returncode == 0 and "0.1.0" in version.stdout


BAD_INPUTS = {
    "short q": ["inspect", "--robot", "lwr4plus", "--q", "0.1,0.2,0.3"],
    "long q": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,0,0,0,0,0"],
    "nan q": ["inspect", "--robot", "lwr4plus", "--q", "0,0,nan,0,0,0,0"],
    "inf q": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,-inf,0,0,0"],
    "unparsable q": ["inspect", "--robot", "lwr4plus", "--q", "0,0,zero,0,0,0,0"],
    "empty entry": ["inspect", "--robot", "lwr4plus", "--q", "0,,0,0,0,0,0"],
    "empty q": ["inspect", "--robot", "lwr4plus", "--q", ""],
    "missing q": ["inspect", "--robot", "lwr4plus"],
    "unknown robot": ["inspect", "--robot", "ur5", "--q", "0,0,0,0,0,0"],
    "missing file": ["inspect", "--urdf", "/nonexistent/robot.urdf", "--q", "0"],
    "unknown tip": ["inspect", "--robot", "lwr4plus", "--tip", "nope", "--q", "0,0,0,0,0,0,0"],
    "unknown base": ["inspect", "--urdf", "URDF", "--base", "nope", "--q", "0,0,0,0,0,0,0"],
    "robot and urdf": ["inspect", "--robot", "lwr4plus", "--urdf", "URDF", "--q", "0,0,0,0,0,0,0"],
    "no robot": ["inspect", "--q", "0,0,0,0,0,0,0"],
    "bad beta": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,0,0,0,0", "--beta", "-1"],
    "unparsable beta": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,0,0,0,0", "--beta", "big"],
    "zero speed": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,0,0,0,0", "--speed", "0"],
    "unknown option": ["inspect", "--robot", "lwr4plus", "--q", "0,0,0,0,0,0,0", "--frobnicate"],
    "unknown command": ["frobnicate"],
    "no command": [],
}


@pytest.mark.parametrize("name", sorted(BAD_INPUTS))
def test_bad_input_is_one_line_and_exit_2(name, lwr_path):
    args = [str(lwr_path) if a == "URDF" else a for a in BAD_INPUTS[name]]
    result = run(*args)
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("natmotion: error:"), lines[0]
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--q", "0.1,0.2,0.3"], "q must have 7 entries, got 3"),
        (["--q", "0,0,nan,0,0,0,0"], "q[2] must be finite"),
        (["--q", "0,0,zero,0,0,0,0"], "'zero'"),
        (["--q", "0,0,0,0,0,0,0", "--tip", "nope"], "tip link 'nope'"),
        (["--q", "0,0,0,0,0,0,0", "--beta", "-1"], "beta"),
    ],
)
def test_error_messages_name_the_problem(args, fragment):
    result = run("inspect", "--robot", "lwr4plus", *args)
    assert result.returncode == 2
    assert fragment in result.stderr, result.stderr


def test_missing_file_message():
    result = run("inspect", "--urdf", "/nonexistent/robot.urdf", "--q", "0")
    assert "/nonexistent/robot.urdf" in result.stderr and result.returncode == 2
