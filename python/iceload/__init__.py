"""iceload: a ship's global ice load from IMUs, GNSS, heading, wind and propulsion.

The C++ library (the extension module iceload._iceload) with numpy arrays in and out, and pandas
DataFrames where pandas is installed (docs/python.md):

    read_run(dir)               a run directory's tables: {name: {column: array}}, .frames
    estimate(run_dir, ...)      `iceload estimate`'s estimate.csv, bit for bit, as arrays (a
                                list of run directories of consecutive logs: one log)
    Estimator(vessel, ...)      the streaming estimator: samples in, one row per IMU epoch out
    simulate, score, run        the testbed (`iceload simulate`, `score`, `run`)

Units are the run directory's (README, "The run directory"): SI, degrees where its CSVs have
degrees. A user-input error raises InputError (a ValueError) with the C++ message, which names
file:line and the key; other errors of the library raise RuntimeError.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import Any, Iterator, Optional, Sequence, Union

from . import _iceload
from ._iceload import InputError

__all__ = [
    "InputError",
    "Run",
    "read_run",
    "read_csv",
    "frame",
    "estimate",
    "Estimator",
    "simulate",
    "score",
    "run",
    "pipelines",
    "has_simulator",
    "__version__",
]

InputError.__module__ = __name__
InputError.__doc__ = "A user-input error; its message names the file, line and key at fault."
__version__: str = _iceload.__version__
pipelines: list = list(_iceload.pipelines)  # the pipelines' names: "paper", "aided"
has_simulator: bool = _iceload.has_simulator  # False when built with ICELOAD_BUILD_SIMULATOR=OFF

PathLike = Union[str, "os.PathLike[str]"]


def _path(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


def _options(options: Optional[PathLike]) -> tuple:
    """(file, text) of `options`: a path (os.PathLike, or a str of one line without '=' or '['),
    else a str of TOML text; None: the defaults."""
    if options is None:
        return None, None
    if isinstance(options, os.PathLike):
        return os.fspath(options), None
    if not isinstance(options, str):
        raise TypeError(f"options: a path or TOML text, not {type(options).__name__}")
    if options.strip() == "" or any(c in options for c in "\n=["):
        return None, options
    return options, None


def frame(columns: Mapping):
    """A pandas DataFrame of a {column: array} table (pandas must be installed)."""
    import pandas

    return pandas.DataFrame(dict(columns), copy=False)


class Run(Mapping):
    """A run directory read whole: a mapping from table name to {column: float64 array}.

    Names: imu1..imuN (vessel.toml's [[imu]] files, in order), gnss, heading, wind, propulsion,
    speed_log (when the run has one), truth/<stem> for each truth/*.csv (truth/motion,
    truth/loads), estimate (estimate.csv) when present. Every column of each file's header, in
    its order; with sensors/utc_start.txt, a `utc` column (Unix s) after `t`.
    """

    def __init__(self, dir: str, tables: dict, files: dict, utc_start: Optional[float]):
        self.dir = dir
        self.tables = tables
        self.files = files  # name -> the file read
        self.utc_start = utc_start  # Unix s of t = 0 (sensors/utc_start.txt), or None
        self._frames = None

    def __getitem__(self, name: str) -> dict:
        return self.tables[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self.tables)

    def __len__(self) -> int:
        return len(self.tables)

    @property
    def imus(self) -> list:
        """The IMU tables, imu1..imuN."""
        return [self.tables[n] for n in self.tables if n.startswith("imu")]

    @property
    def frames(self) -> dict:
        """{name: pandas.DataFrame} of the same tables (the arrays are shared, not copied)."""
        if self._frames is None:
            self._frames = {name: frame(t) for name, t in self.tables.items()}
        return self._frames

    def __repr__(self) -> str:
        return f"Run({self.dir!r}: {', '.join(self.tables)})"


def read_run(dir: PathLike, pandas: bool = False) -> Union[Run, dict]:
    """The run directory's streams, truth and estimate as numpy arrays (a Run), read by the
    project's own CSV reader; with pandas=True, {name: DataFrame} instead."""
    r = _iceload.read_run(os.fspath(dir))
    run_ = Run(os.fspath(dir), r["tables"], r["files"], r["utc_start"])
    return run_.frames if pandas else run_


def read_csv(file: PathLike, pandas: bool = False):
    """One CSV table of the run directory's format: {column: array} (or a DataFrame)."""
    table = _iceload.read_csv(os.fspath(file))
    return frame(table) if pandas else table


def estimate(
    run_dir: Union[PathLike, Sequence[PathLike]],
    pipeline: str = "paper",
    smooth: bool = False,
    options: Optional[PathLike] = None,
    output: Optional[PathLike] = None,
    vessel: Optional[PathLike] = None,
    events: Optional[list] = None,
    pandas: bool = False,
):
    """`iceload estimate RUN_DIR... --pipeline PIPELINE [--smooth] [--options F] [--vessel V]
    [-o OUTPUT]`: {column: array} with estimate.csv's columns, equal bit for bit to the
    command's file. `run_dir`: a run directory, or a list of run directories of consecutive logs
    read as one log (README, "Several run directories as one log"; the first one's vessel.toml).
    `options`: an options TOML file or its text; `output`: also write the CSV there (else a
    temporary is used); `events`: a list to which the pipeline's events are appended as
    (t, message); pandas=True: a DataFrame."""
    opt_file, opt_text = _options(options)
    if isinstance(run_dir, (str, bytes, os.PathLike)):
        run_dirs = [os.fspath(run_dir)]
    else:
        run_dirs = [os.fspath(d) for d in run_dir]
    columns, ev = _iceload.estimate(
        run_dirs, pipeline, bool(smooth), opt_file, opt_text, _path(output), _path(vessel)
    )
    if events is not None:
        events.extend(ev)
    return frame(columns) if pandas else columns


class Estimator(_iceload.Estimator):
    """The streaming estimator (the pipelines' seam, behind the ingestion guard, as `iceload
    estimate` and `iceload live` run it): give samples in time order, samples at time t before
    the IMU epoch at t. Units of the run directory's CSVs:

        gnss(t, lat_deg, lon_deg, alt, fix_quality=-1, hdop=nan)   -1 / nan: not logged
        heading(t, heading_deg)                                    true
        wind(t, speed, angle_deg)                                  relative (MWV)
        propulsion(t, rpm_port, rpm_stbd, pd_port, pd_stbd, rudder_port_deg, rudder_stbd_deg)
        speed_log(t, along, across)                                m/s, body axes
        imu(t, f, omega, valid=None)                               (n_imus, 3) arrays, SI

    imu() returns that epoch's estimate as {column: float} (estimate.csv's columns, `columns`)
    or None while the pipeline initialises. events() gives the pipeline's events since the last
    call as [(t, message)]; finish() ends the stream with the health summary's events.
    """

    def __init__(
        self,
        vessel: PathLike,
        pipeline: str = "aided",
        options: Optional[PathLike] = None,
        utc_start: Optional[float] = None,
    ):
        opt_file, opt_text = _options(options)
        super().__init__(os.fspath(vessel), pipeline, opt_file, opt_text, utc_start)


def simulate(
    scenario: PathLike,
    out_dir: PathLike,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    noise_free: bool = False,
) -> dict:
    """`iceload simulate SCENARIO -o OUT_DIR [--seed N] [--duration S] [--noise-free]`: the run
    directory written; returns the simulation's summary."""
    return _iceload.simulate(os.fspath(scenario), os.fspath(out_dir), seed, duration, noise_free)


def score(
    run_dir: PathLike, scenario: Optional[PathLike] = None, skip: Optional[float] = None
) -> dict:
    """`iceload score RUN_DIR [--scenario F] [--skip S]`: RUN_DIR/metrics.json written; returns
    its content."""
    return json.loads(_iceload.score(os.fspath(run_dir), _path(scenario), skip))


def run(
    scenario: PathLike,
    out_dir: PathLike,
    pipeline: Optional[str] = None,
    smooth: bool = False,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    report: bool = False,
) -> dict:
    """`iceload run SCENARIO -o OUT_DIR [--pipeline P] [--smooth] [--seed N] [--duration S]`,
    the closed loop (simulate, calibrate, [identify,] estimate, score); the HTML report only with
    report=True. Returns {'metrics': metrics.json's content, 'simulation': summary,
    'estimate_wall', 'calibration': per IMU (droll, dpitch, dyaw) deg or None, 'identified',
    'events': [(t, message)]}."""
    r: dict[str, Any] = _iceload.run(
        os.fspath(scenario), os.fspath(out_dir), pipeline, bool(smooth), seed, duration,
        bool(report),
    )
    r["metrics"] = json.loads(r["metrics"])
    return r
