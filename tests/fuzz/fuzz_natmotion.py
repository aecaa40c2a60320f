"""Time-boxed property-based fuzzing (hypothesis) of the URDF loader, the CLI, the real-time step and
the trial-file reader: ``make fuzz`` (FUZZ_SECONDS, default 180 s, split evenly over the targets).

Properties:
- loader: a mutated LWR 4+ URDF (attribute values replaced by random numbers and text, elements
  duplicated or dropped, extra joints between random links, a mimic element added) either loads,
  and then gives finite dynamics at a random q, or raises ModelError/ValueError; nothing else, within 5 s.
- cli: ``natmotion inspect`` with random option values exits 0 or 2 with at most one stderr line.
- step: random poses near the tool pose and random measured q give a StepStatus, and q_desired stays
  finite and within the joint limits.
- trials: a mutated trial file (bytes flipped, truncated, gzip-damaged, absurd numbers) is read or
  raises ValueError.

Before each example the input is written to OUT/<target>.last, so a crash of the extension leaves
the input that caused it (add it to tests/corpus then). Exit status 0 when no property failed.
"""

from __future__ import annotations

import argparse
import contextlib
import gzip
import io
import random
import re
import sys
import time
import warnings
from pathlib import Path

import natmotion
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from natmotion import ModelError, Robot, cli

REPO = Path(__file__).resolve().parents[2]
LWR = (REPO / "models" / "kuka_lwr4plus.urdf").read_text()
TRIAL_CORPUS = REPO / "tests" / "corpus" / "trials"
ATTRIBUTE = re.compile(r'(\w+)="([^"]*)"')
LINKS = re.findall(r'<link name="([^"]+)"', LWR)

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(["nan", "inf", "-inf", "", "abc", "1e308", "-1e308", "1e-320", "0", "-0", "1 2", "0x10", " 1 "]),
)
TEXT = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12)


def record(out: Path, target: str, data) -> None:
    (out / f"{target}.last").write_text(data if isinstance(data, str) else repr(data))


def mutate_urdf(text: str, draw) -> str:
    """Replace some attribute values, duplicate or drop some elements, add joints between links."""
    values = list(ATTRIBUTE.finditer(text))
    pieces, last = [], 0
    chosen = set(draw(st.lists(st.integers(0, len(values) - 1), max_size=6)))
    for index, match in enumerate(values):
        if index in chosen and match.group(1) != "name":
            value = draw(st.one_of(NUMBERS.map(str), TEXT)).replace('"', "").replace("<", "").replace("&", "")
            pieces.append(text[last : match.start(2)] + value)
            last = match.end(2)
    text = "".join(pieces) + text[last:]
    for _ in range(draw(st.integers(0, 2))):
        parent, child = draw(st.sampled_from(LINKS)), draw(st.sampled_from(LINKS))
        kind = draw(st.sampled_from(["fixed", "revolute", "floating", "planar", "continuous", "prismatic"]))
        joint = (
            f'<joint name="fuzz{draw(st.integers(0, 99))}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
            "</joint>"
        )
        text = text.replace("</robot>", joint + "</robot>")
    if draw(st.booleans()):  # a mimic joint: coupled on the chain, locked off it, or an error (cycle, limits)
        joints = re.findall(r'<joint name="([^"]+)"', text)
        follower, leader = draw(st.sampled_from(joints)), draw(st.sampled_from(joints))
        factor = st.one_of(st.floats(-3.0, 3.0), NUMBERS)
        mimic = f'<mimic joint="{leader}" multiplier="{draw(factor)}" offset="{draw(factor)}"/>'
        at = text.find("</joint>", text.find(f'<joint name="{follower}"'))
        text = text[:at] + mimic + text[at:]
    if draw(st.booleans()):
        elements = list(re.finditer(r"<(inertial|limit|dynamics|origin|mimic)[^>]*?(/>|>.*?</\1>)", text, re.S))
        if elements:
            e = elements[draw(st.integers(0, len(elements) - 1))]
            text = text[: e.start()] + (e.group(0) * 2 if draw(st.booleans()) else "") + text[e.end() :]
    return text


def loader_property(out: Path):
    @given(st.data())
    def prop(data):
        text = mutate_urdf(LWR, data.draw)
        record(out, "loader", text)
        try:
            robot = Robot.from_urdf_string(text, tip=data.draw(st.sampled_from([None, "lwr_link_7"])))
        except (ModelError, ValueError):
            return
        q = [data.draw(st.floats(max(lo, -10), min(hi, 10))) for lo, hi in zip(robot.lower_limits, robot.upper_limits)]
        try:
            ops = robot.operational_space(q)
        except ValueError:
            return  # singular A, reported
        for name in ("mass_matrix", "jacobian", "lambda_v", "lambda_w", "lambda_inv", "jv_bar", "nullspace"):
            assert np.isfinite(getattr(ops, name)).all(), name

    return prop


def cli_property(out: Path):
    options = ["--beta", "--tau-max", "--speed", "--angular-speed", "--q", "--tip", "--base"]

    @given(
        st.lists(st.tuples(st.sampled_from(options), st.one_of(NUMBERS.map(str), TEXT)), max_size=3),
        st.lists(NUMBERS, min_size=0, max_size=8),
    )
    def prop(pairs, q):
        argv = ["inspect", "--robot", "lwr4plus", "--q", ",".join(str(v) for v in q)]
        for option, value in pairs:
            argv += [option, value]
        record(out, "cli", argv)
        err = io.StringIO()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err), warnings.catch_warnings():
            warnings.simplefilter("error")
            status = cli.main(argv)
        assert status in (0, 2), (argv, status)
        assert len(err.getvalue().strip().splitlines()) <= 1, err.getvalue()

    return prop


def step_property(out: Path):
    robot = natmotion.models.lwr4plus()
    lower, upper = robot.lower_limits, robot.upper_limits
    q0 = np.array([0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1])

    @given(
        st.lists(
            st.tuples(
                st.lists(st.floats(-0.02, 0.02), min_size=3, max_size=3),
                st.lists(st.floats(-1.1, 1.1), min_size=4, max_size=4),
                st.one_of(st.none(), st.lists(st.floats(-3.2, 3.2), min_size=7, max_size=7)),
            ),
            min_size=1,
            max_size=40,
        )
    )
    def prop(inputs):
        record(out, "step", inputs)
        step = natmotion.make_step(robot, "damped", q0)
        home = robot.forward_kinematics(q0)
        for offset, quaternion, measured in inputs:
            position = home[:3, 3] + np.array(offset)
            status = (
                step.step(position, quaternion, measured) if measured is not None else step.step(position, quaternion)
            )
            assert isinstance(status, natmotion.StepStatus)
            qd = step.q_desired
            assert np.isfinite(qd).all()
            assert (qd >= lower).all() and (qd <= upper).all(), (status, qd)

    return prop


def trials_property(out: Path):
    from natmotion.trials import read_trial

    seeds = [p for p in sorted(TRIAL_CORPUS.glob("*.csv")) if p.stat().st_size > 1000]
    valid = seeds[0].read_text().splitlines()
    # A valid file: the corpus file with the bad row replaced by its neighbour.
    header, rows = valid[0], valid[1:]

    @given(st.data())
    def prop(data):
        cells = [row.split(",") for row in rows]
        for _ in range(data.draw(st.integers(0, 4))):
            r, c = data.draw(st.integers(0, len(cells) - 1)), data.draw(st.integers(0, 17))
            cells[r][c] = data.draw(st.one_of(NUMBERS.map(str), TEXT)).replace(",", "").replace("\n", "")
        raw = ("\n".join([header] + [",".join(c) for c in cells]) + "\n").encode("utf-8", "replace")
        if data.draw(st.booleans()):
            raw = gzip.compress(raw, mtime=0)
            suffix = ".csv.gz"
        else:
            suffix = ".csv"
        damage = data.draw(st.sampled_from(["none", "truncate", "flip"]))
        if damage == "truncate":
            raw = raw[: data.draw(st.integers(0, len(raw)))]
        elif damage == "flip" and raw:
            b = bytearray(raw)
            for _ in range(data.draw(st.integers(1, 8))):
                b[data.draw(st.integers(0, len(b) - 1))] ^= data.draw(st.integers(1, 255))
            raw = bytes(b)
        path = out / f"fuzz_trial{suffix}"
        path.write_bytes(raw)
        record(out, "trials", raw.hex())
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                frame = read_trial(path)
            except ValueError:
                return
        assert np.isfinite(frame[["time", "fx", "px"]].to_numpy(dtype=float)).all()

    return prop


#: Longest accepted time per example: a hang of the loader is a failure.
DEADLINE_MS = {"loader": 5000, "cli": 20000, "step": 20000, "trials": 5000}
ROUND_EXAMPLES = {"loader": 100, "cli": 10, "step": 20, "trials": 100}
TARGETS = {"loader": loader_property, "cli": cli_property, "step": step_property, "trials": trials_property}


def run_for(make_property, seconds: float, round_examples: int, deadline_ms: int) -> int:
    """Run the property in rounds of fresh random examples until `seconds` have passed; rounds run."""
    end = time.monotonic() + seconds
    rounds = 0
    while time.monotonic() < end:
        settings(
            max_examples=round_examples, deadline=deadline_ms, database=None, suppress_health_check=list(HealthCheck)
        )(make_property())()
        rounds += 1
    return rounds


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=180.0, help="total time budget in s (default 180)")
    parser.add_argument("--out", default="build/fuzz", help="folder for the last input of each target")
    parser.add_argument("--targets", default=",".join(TARGETS), help="comma-separated subset of " + ",".join(TARGETS))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    targets = [t.strip() for t in args.targets.split(",") if t.strip()]
    random.seed()
    failed = 0
    for target in targets:
        started = time.monotonic()
        try:
            rounds = run_for(
                lambda target=target: TARGETS[target](out),
                args.seconds / len(targets),
                ROUND_EXAMPLES[target],
                DEADLINE_MS[target],
            )
            print(
                f"fuzz {target:7s}: {rounds * ROUND_EXAMPLES[target]} examples in {time.monotonic() - started:.0f} s, no failure",
                flush=True,
            )
        except Exception as error:  # a failed property: hypothesis has printed the falsifying example
            failed += 1
            print(
                f"fuzz {target:7s}: FAILED after {time.monotonic() - started:.0f} s: {type(error).__name__}: "
                f"{str(error)[:500]}",
                flush=True,
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
