"""A virtual environment with natmotion's default dependencies only (numpy), as a plain
``pip install .`` gives: the wheel that ``make python`` built (build/dist), installed without its
extras, and the numpy of the test environment copied in (same version, no network).

Shared by test_plain_install.py and test_readme.py; built once per test session.
"""

from __future__ import annotations

import importlib.metadata
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path
from typing import Dict, Optional

REPO = Path(__file__).resolve().parents[2]
WHEEL_DIR = REPO / "build" / "dist"
#: Modules of the optional extras; none of them may be importable in the plain environment.
EXTRA_MODULES = ("matplotlib", "scipy", "pandas", "scikit_posthocs", "distributed", "pinocchio", "pytest")

_cache: Dict[str, Path] = {}


def built_wheel() -> Path:
    """The natmotion wheel of build/dist (AssertionError with what to do when there is none)."""
    wheels = sorted(WHEEL_DIR.glob("natmotion-*.whl"), key=lambda p: p.stat().st_mtime)
    assert wheels, f"no natmotion wheel in {WHEEL_DIR}: run 'make python' first"
    return wheels[-1]


def _copy_distribution(name: str, site_packages: Path) -> None:
    """Every file of an installed distribution (its RECORD), into another site-packages."""
    distribution = importlib.metadata.distribution(name)
    for file in distribution.files or []:
        source = Path(distribution.locate_file(file))
        if file.parts[0] == ".." or not source.is_file():
            continue  # scripts outside site-packages; numpy's f2py is not needed
        target = site_packages / file
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target)


def plain_environment(base: Path) -> Path:
    """The bin/ folder of a venv under `base` with natmotion and numpy only (created once per session)."""
    if "bin" in _cache:
        return _cache["bin"]
    venv = base / "plain-venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "--quiet",
            "--no-deps",
            "--no-index",
            str(built_wheel()),
        ],
        check=True,
    )
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    _copy_distribution("numpy", Path(purelib))
    _cache["bin"] = venv / "bin"
    return _cache["bin"]


def run(bin_dir: Path, args, cwd: Optional[Path] = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """A program of bin_dir (natmotion, python, ...) with only that venv on PATH and no PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    program = args[0] if os.path.isabs(args[0]) else str(bin_dir / args[0])
    return subprocess.run([program, *args[1:]], capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)


def full_environment() -> Path:
    """The bin/ folder of the environment running the tests (natmotion with the test extra)."""
    return Path(sysconfig.get_paths()["scripts"])
