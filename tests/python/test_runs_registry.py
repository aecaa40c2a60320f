"""The results runs have one home, natmotion.runs.RUNS: `make results` runs it, the report names its commands,
and every command is one the command line accepts."""

import re
from pathlib import Path

import pytest
from natmotion.cli import attach_negative_values, build_parser
from natmotion.runs import KINDS, RUNS, main

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("run", RUNS, ids=lambda run: run.folder)
def test_every_command_parses(run):
    arguments = attach_negative_values([*run.args, "--out", f"results/{run.folder}"])
    parsed = build_parser(arguments).parse_args(arguments)
    assert parsed.out == f"results/{run.folder}"
    assert run.kind in KINDS


def test_folders_are_unique_and_sections_titled():
    folders = [run.folder for run in RUNS]
    assert len(folders) == len(set(folders))
    assert all(run.title for run in RUNS if run.has_section)


def test_make_results_runs_the_registry_and_repeats_no_command():
    makefile = (REPO / "Makefile").read_text()
    recipe = re.search(r"^results:.*?\n((?:\t.*\n)+)", makefile, re.MULTILINE).group(1)
    assert "-m natmotion.runs" in recipe
    assert "natmotion study" not in recipe and "natmotion trials" not in recipe


def test_list_and_unknown_run(capsys):
    assert main(["--list", "--only", "trials", "workspace"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert listed == [
        "natmotion study workspace --compare-methods --out results/workspace",
        "natmotion trials run --out results/trials",
    ]
    with pytest.raises(SystemExit) as raised:
        main(["--only", "trails"])
    assert raised.value.code == 2
    assert "--only: no run named trails" in capsys.readouterr().err


def test_a_failing_run_stops_the_rest(tmp_path, capsys):
    """An invalid option fails the first run (exit 2) and no later run starts."""
    from natmotion import runs

    broken = (runs.Run("broken", "Broken", ("study", "workspace", "--trials", "0"), "workspace"), RUNS[0])
    assert runs.run(broken, str(tmp_path)) == 2
    err = capsys.readouterr().err
    assert "broken failed (exit 2); later runs not started" in err
    assert not (tmp_path / "workspace").exists()
