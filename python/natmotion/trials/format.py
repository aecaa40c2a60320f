"""The trial file format of the hands-on user trials (Petersen et al. 2015, V-B), shared by the
simulated trials and by real recordings.

One trial is one CSV file (``.csv``, or gzip-compressed ``.csv.gz``) with a header line and one
line per sample. The columns, written in this order (readers accept any order):

====================  =======  ===========================================================
column                unit     meaning
====================  =======  ===========================================================
``time``              s        sample time; any origin, any (also irregular) sampling,
                               strictly increasing
``px, py, pz``        m        tool point position in the robot base frame
``qw, qx, qy, qz``    --       tool orientation in the base frame, unit quaternion, scalar
                               first (|q| within 1e-3 of 1; q and -q are the same rotation)
``fx, fy, fz``        N        force the HAND applies to the tool, base frame
``tx, ty, tz``        Nm       torque the HAND applies to the tool, base frame, about the
                               tool point (the F/T sensor reading transformed there)
``subject``           --       subject id (text or integer; read back as text)
``controller``        --       redundancy controller, any name (e.g. active, fixed_posture,
                               elbow_up, damped)
``path``              --       integer id of the order of the reference points
``repetition``        --       integer repetition number
====================  =======  ===========================================================

Sign convention: the wrench is the one applied BY the hand TO the tool, so the power the hand
transfers to the tool is ``f . v + t . omega`` (tool point velocity v, angular velocity omega,
both in the base frame). A force sensor between flange and handle measures the wrench the tool
exerts on the hand side; negate it if the sensor reports the opposite sign.

The four metadata columns are constant within a file. Every other value is a finite number
within VALUE_BOUNDS (far beyond any hand-held tool; they keep every product of the analysis
finite), samples are at least MIN_TIME_STEP apart; a trial has at least 2 samples. Rows in error messages are counted from 1 at the first data line
below the header.
"""

from __future__ import annotations

import math
import zlib
from pathlib import Path
from typing import Union

import numpy as np
import numpy.typing as npt
import pandas as pd

#: The columns of a trial file, in the order write_trial() writes them.
TRIAL_COLUMNS = (
    "time",
    "px",
    "py",
    "pz",
    "qw",
    "qx",
    "qy",
    "qz",
    "fx",
    "fy",
    "fz",
    "tx",
    "ty",
    "tz",
    "subject",
    "controller",
    "path",
    "repetition",
)
#: The per-trial constant columns.
METADATA_COLUMNS = ("subject", "controller", "path", "repetition")
#: The per-sample numeric columns.
SAMPLE_COLUMNS = TRIAL_COLUMNS[:14]
#: Largest accepted | |q| - 1 |.
QUATERNION_NORM_TOLERANCE = 1e-3
#: Largest accepted magnitude per column, with its unit: positions 1 km, hand forces 10 kN and
#: torques 1 kNm (a hand applies well under 1 kN), times 1e9 s, integer ids 1e9.
VALUE_BOUNDS = {
    "time": (1e9, "s"),
    **{c: (1e3, "m") for c in ("px", "py", "pz")},
    **{c: (1e4, "N") for c in ("fx", "fy", "fz")},
    **{c: (1e3, "Nm") for c in ("tx", "ty", "tz")},
    "path": (1e9, ""),
    "repetition": (1e9, ""),
}
#: Smallest accepted time between samples, in [s] (the 1 microsecond resolution of write_trial).
MIN_TIME_STEP = 1e-6
#: File name endings read_trials() collects in a directory.
TRIAL_SUFFIXES = (".csv", ".csv.gz")

PathLike = Union[str, Path]


def trial_name(path: PathLike) -> str:
    """The trial name of a file: its name without ``.csv`` or ``.csv.gz``."""
    name = Path(path).name
    for suffix in sorted(TRIAL_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return Path(path).stem


def validate_trial(frame: pd.DataFrame, source: str = "trial") -> None:
    """Raise ValueError, naming ``source`` and the problem, unless ``frame`` is one valid trial:
    every column of TRIAL_COLUMNS present (others are ignored), at least 2 samples, finite sample
    values, integer ``path`` and ``repetition``, non-empty ``subject`` and ``controller``,
    metadata constant, time strictly increasing, quaternion norms within 1e-3 of 1."""
    missing = [c for c in TRIAL_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"{source}: missing columns: {', '.join(missing)}")
    if len(frame) < 2:
        raise ValueError(f"{source}: {len(frame)} sample(s); a trial needs at least 2")
    for column in SAMPLE_COLUMNS + ("path", "repetition"):
        values = _finite_numbers(frame[column], column, source)
        bound, unit = VALUE_BOUNDS.get(column, (math.inf, ""))
        beyond = np.flatnonzero(np.abs(values) > bound)
        if beyond.size:
            row = int(beyond[0])
            raise ValueError(
                f"{source}: column '{column}', row {row + 1}: value {values[row]:g} is beyond "
                f"the bound |{column}| <= {bound:g}{' ' + unit if unit else ''}"
            )
    for column in ("path", "repetition"):
        values = _finite_numbers(frame[column], column, source)
        fractional = np.flatnonzero(values != np.round(values))
        if fractional.size:
            row = int(fractional[0])
            raise ValueError(f"{source}: column '{column}', row {row + 1}: {values[row]:g} is not an integer")
    for column in ("subject", "controller"):
        empty = np.flatnonzero(frame[column].astype(str).str.strip().to_numpy() == "")
        if empty.size:
            raise ValueError(f"{source}: column '{column}', row {int(empty[0]) + 1}: empty value")
    for column in METADATA_COLUMNS:
        distinct = pd.unique(frame[column].astype(str))
        if len(distinct) > 1:
            shown = ", ".join(repr(v) for v in distinct[:5])
            raise ValueError(f"{source}: metadata column '{column}' is not constant within the file: {shown}")
    time = frame["time"].to_numpy(dtype=float)
    not_increasing = np.flatnonzero(np.diff(time) <= 0.0)
    if not_increasing.size:
        row = int(not_increasing[0]) + 1
        raise ValueError(
            f"{source}: time not strictly increasing at row {row + 1} (time {time[row]!r} after {time[row - 1]!r})"
        )
    too_close = np.flatnonzero(np.diff(time) < MIN_TIME_STEP)
    if too_close.size:
        row = int(too_close[0]) + 1
        raise ValueError(
            f"{source}: samples closer than {MIN_TIME_STEP:g} s at row {row + 1} "
            f"(time {time[row]!r} after {time[row - 1]!r})"
        )
    norm = np.linalg.norm(frame[["qw", "qx", "qy", "qz"]].to_numpy(dtype=float), axis=1)
    off = np.flatnonzero(np.abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE)
    if off.size:
        row = int(off[0])
        raise ValueError(
            f"{source}: quaternion norm {norm[row]:.6g} at row {row + 1} "
            f"is not within {QUATERNION_NORM_TOLERANCE:g} of 1"
        )


def write_trial(
    path: PathLike,
    time: npt.ArrayLike,
    position: npt.ArrayLike,
    quaternion: npt.ArrayLike,
    force: npt.ArrayLike,
    torque: npt.ArrayLike,
    subject: Union[str, int],
    controller: str,
    path_id: int,
    repetition: int,
) -> Path:
    """Write one trial file (gzip-compressed if ``path`` ends in ``.gz``) and return its path.

    ``time`` (N,) [s]; ``position`` (N,3) [m]; ``quaternion`` (N,4) scalar first (w, x, y, z);
    ``force`` (N,3) [N] and ``torque`` (N,3) [Nm] applied by the hand, about the tool point; all
    in the base frame (see the module docstring). Numbers are written with 9 significant digits
    ('%.9g': 1 microsecond time resolution up to 1000 s). ValueError on wrong shapes or on data
    that validate_trial() rejects; nothing is written then."""
    path = Path(path)
    time = np.asarray(time, dtype=float)
    if time.ndim != 1:
        raise ValueError(f"{path}: time must be one-dimensional, got shape {time.shape}")
    blocks = {}
    for name, values, width in (
        ("position", position, 3),
        ("quaternion", quaternion, 4),
        ("force", force, 3),
        ("torque", torque, 3),
    ):
        values = np.asarray(values, dtype=float)
        if values.shape != (time.size, width):
            raise ValueError(f"{path}: {name} must have shape ({time.size}, {width}), got {values.shape}")
        blocks[name] = values
    samples = np.column_stack([time, blocks["position"], blocks["quaternion"], blocks["force"], blocks["torque"]])
    frame = pd.DataFrame(samples, columns=list(SAMPLE_COLUMNS))
    frame["subject"] = str(subject)
    frame["controller"] = str(controller)
    frame["path"] = int(path_id)
    frame["repetition"] = int(repetition)
    validate_trial(frame, str(path))
    frame.to_csv(path, index=False, float_format="%.9g")
    return path


def read_trial(path: PathLike) -> pd.DataFrame:
    """One trial file as a DataFrame with the columns TRIAL_COLUMNS in order: float sample columns,
    ``subject`` and ``controller`` as text, ``path`` and ``repetition`` as integers.
    FileNotFoundError if ``path`` does not exist; ValueError naming the file and the problem if
    it is not a valid trial file (unknown, missing or repeated columns; non-numeric, NaN or
    infinite values; fewer than 2 samples; time not strictly increasing; quaternion not unit;
    metadata not constant)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"trial file not found: {path}")
    if path.is_dir():
        raise ValueError(f"{path}: is a directory; read_trials() reads a directory of trial files")
    try:
        raw = pd.read_csv(path, header=None, dtype=str, na_filter=False, compression="infer")
    except pd.errors.EmptyDataError:
        raise ValueError(f"{path}: empty file, no header line") from None
    except (pd.errors.ParserError, UnicodeDecodeError, OSError, EOFError, zlib.error) as error:
        # OSError includes gzip.BadGzipFile; a truncated .gz ends in EOFError, a corrupt one in zlib.error.
        raise ValueError(f"{path}: not a readable CSV file: {error or type(error).__name__}") from None
    header = [str(name).strip() for name in raw.iloc[0]]
    _check_header(header, str(path))
    body = raw.iloc[1:].fillna("").reset_index(drop=True)
    body.columns = header
    frame = pd.DataFrame({column: _finite_numbers(body[column], column, str(path)) for column in SAMPLE_COLUMNS})
    frame["subject"] = body["subject"].str.strip()
    frame["controller"] = body["controller"].str.strip()
    for column in ("path", "repetition"):
        frame[column] = _finite_numbers(body[column], column, str(path))
    validate_trial(frame, str(path))
    frame["path"] = frame["path"].astype(np.int64)
    frame["repetition"] = frame["repetition"].astype(np.int64)
    return frame


def read_trials(path: PathLike) -> pd.DataFrame:
    """Every trial of ``path`` in one DataFrame: ``path`` is one trial file, or a directory whose
    ``*.csv`` and ``*.csv.gz`` files (not sub-directories) are read in name order. A first column
    ``trial`` holds each file's name without ``.csv``/``.csv.gz``. FileNotFoundError if ``path``
    does not exist; ValueError for an invalid file (see read_trial), a directory without trial
    files, or two files with the same trial name."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"trial path not found: {path}")
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.is_file() and p.name.endswith(TRIAL_SUFFIXES))
        if not files:
            raise ValueError(f"{path}: no trial files (*.csv, *.csv.gz) in the directory")
    else:
        files = [path]
    names = [trial_name(p) for p in files]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"{path}: several files for the same trial name: {', '.join(repeated)}")
    frames = []
    for name, file in zip(names, files):
        frame = read_trial(file)
        frame.insert(0, "trial", name)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def _check_header(header: list, source: str) -> None:
    """ValueError naming repeated, unknown and missing columns of a header line."""
    repeated = sorted({c for c in header if header.count(c) > 1})
    if repeated:
        raise ValueError(f"{source}: repeated columns: {', '.join(repeated)}")
    unknown = [c for c in header if c not in TRIAL_COLUMNS]
    missing = [c for c in TRIAL_COLUMNS if c not in header]
    problems = []
    if unknown:
        problems.append(f"unknown columns: {', '.join(repr(c) for c in unknown)}")
    if missing:
        problems.append(f"missing columns: {', '.join(missing)}")
    if problems:
        raise ValueError(f"{source}: {'; '.join(problems)} (expected {', '.join(TRIAL_COLUMNS)})")


def _finite_numbers(values: pd.Series, column: str, source: str) -> np.ndarray:
    """``values`` as a float array; ValueError naming the column and the first row whose value is
    not a finite number (text, empty, NaN or infinite)."""
    numbers = pd.to_numeric(values, errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero(~np.isfinite(numbers))
    if bad.size:
        row = int(bad[0])
        raise ValueError(
            f"{source}: column '{column}', row {row + 1}: value {values.iloc[row]!r} is not a finite number"
        )
    return numbers
