"""Run every case of a CASES file through the design-review notebook, in parallel processes.

Each case runs in its own process (``python -m coach_model.report._worker``) started by one of
``jobs`` threads; the thread waits at most the case's hard time limit, then kills the process and
its kernel (psutil: the whole process tree). See :mod:`coach_model.report`.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from .cases import DEFAULT_TIMEOUT_S, CaseSpec, load_cases

__all__ = ["DEFAULT_NOTEBOOK", "NOTEBOOK", "PLOTLY_RENDERER", "CaseResult", "ReportRun",
           "environment", "package_info", "run_reports"]

#: The design-review notebook, by name in the repository's ``notebooks/`` directory.
NOTEBOOK = "07_design_review.ipynb"
#: Its path in a source checkout (the notebooks are not installed with the package).
DEFAULT_NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / NOTEBOOK
#: The plotly renderer the kernel runs with: the figure JSON (for the report) and HTML.
PLOTLY_RENDERER = "plotly_mimetype+notebook"
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


@dataclass(frozen=True)
class CaseResult:
    """One case of a batch: whether its report was made, and its design check.

    Attributes
    ----------
    name : str
        The case.
    status : {"ok", "failed"}
        "ok" when the notebook ran and the report was written.
    error : str or None
        Why the case failed.
    error_kind : str or None
        "parameters", "numerical", "notebook", "timeout", "kernel died", "export" or
        "runner".
    passed : bool or None
        The design check's verdict (every applicable criterion); None without a check.
    kept : bool
        True when an earlier run's files were kept (a rerun without ``overwrite``).
    stale : bool
        True when a kept case's CASES entry has changed since (rerun with ``overwrite``).
    case_dir : pathlib.Path
        ``DIR/<case>``: ``case.json``, ``executed.ipynb``, ``report.html``, ``run.log``.
    record : dict
        The case's ``case.json``.
    """

    name: str
    status: str
    error: str | None
    error_kind: str | None
    passed: bool | None
    kept: bool
    stale: bool
    case_dir: Path
    record: dict[str, Any] = field(repr=False)

    @property
    def report(self) -> Path | None:
        """The HTML report, or None when none was written."""
        name = self.record.get("files", {}).get("report")
        return self.case_dir / name if name else None


@dataclass(frozen=True)
class ReportRun:
    """What :func:`run_reports` did.

    Attributes
    ----------
    results : tuple of CaseResult
        One per case of the CASES file, in its order.
    index : pathlib.Path
        ``DIR/index.html``.
    out_dir : pathlib.Path
        The output directory.
    """

    results: tuple[CaseResult, ...]
    index: Path
    out_dir: Path

    @property
    def failed(self) -> tuple[CaseResult, ...]:
        """The cases whose report could not be made."""
        return tuple(r for r in self.results if r.status != "ok")

    @property
    def ok(self) -> bool:
        """True when every case's report was made (design verdicts aside)."""
        return not self.failed

    @property
    def exit_status(self) -> int:
        """0 when every case succeeded, 1 when any failed [-]."""
        return 0 if self.ok else 1


def package_info() -> dict[str, str]:
    """The package's version and, in a git checkout, its commit.

    Returns
    -------
    dict of str to str
        ``version`` (installed metadata, "unknown" without) and ``source`` ("git COMMIT",
        with " (modified)" when the tree has changes, or "").
    """
    from importlib.metadata import PackageNotFoundError, version

    try:
        out = {"version": version("coach_model")}
    except PackageNotFoundError:
        out = {"version": "unknown"}
    root = Path(__file__).resolve().parents[2]
    out["source"] = ""
    if (root / ".git").exists():
        try:
            commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                                    capture_output=True, text=True, timeout=10).stdout.strip()
            dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--",
                                    "coach_model"], capture_output=True, text=True,
                                   timeout=10).stdout.strip()
            if commit:
                out["source"] = f"git {commit}" + (" (modified)" if dirty else "")
        except (OSError, subprocess.SubprocessError):
            pass
    return out


def environment() -> dict[str, str]:
    """The environment the reports are made in: Python, key libraries, platform.

    Returns
    -------
    dict of str to str
        ``python``, ``platform``, the versions of numpy, scipy, plotly, papermill, nbconvert,
        nbformat, and the ``PLOTLY_RENDERER`` and BLAS thread variables the kernel runs with.
    """
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": f"{platform.python_implementation()} {platform.python_version()}",
           "executable": sys.executable, "platform": platform.platform()}
    for name in ("numpy", "scipy", "plotly", "papermill", "nbconvert", "nbformat", "ipykernel"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out


def _utc() -> str:
    return _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _kill_tree(proc: subprocess.Popen[bytes]) -> None:
    victims = []
    try:
        import psutil

        parent = psutil.Process(proc.pid)
        victims = parent.children(recursive=True)
    except Exception:  # psutil missing or the process gone
        pass
    try:
        os.killpg(proc.pid, 9)
    except OSError:
        proc.kill()
    for child in victims:  # the kernel runs in a session of its own
        with contextlib.suppress(Exception):
            child.kill()
    proc.wait()


def _read_record(path: Path) -> dict[str, Any] | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _run_one(request: dict[str, Any], env: dict[str, str], hard_s: float) -> dict[str, Any]:
    case_dir = Path(request["case_dir"])
    case_dir.mkdir(parents=True, exist_ok=True)
    path = case_dir / "case.json"
    start = time.monotonic()
    with (case_dir / "run.log").open("wb") as log:
        proc = subprocess.Popen([sys.executable, "-m", "coach_model.report._worker"],
                                stdin=subprocess.PIPE, stdout=log, stderr=subprocess.STDOUT,
                                env=env, cwd=str(case_dir), start_new_session=True)
        assert proc.stdin is not None
        proc.stdin.write(json.dumps(request).encode())
        proc.stdin.close()
        try:
            code: int | None = proc.wait(timeout=hard_s)
        except subprocess.TimeoutExpired:
            _kill_tree(proc)
            code = None
    record = _read_record(path) or dict(request["record"])
    if code is None:
        record.update(status="failed", error_kind="timeout",
                      error=f"timed out: the case ran longer than its limit of {hard_s:g} s; "
                            "the process and its kernel were killed")
    elif record.get("status") not in ("ok", "failed"):
        record.update(status="failed", error_kind="runner",
                      error=f"the case's process ended with exit status {code} before "
                            "finishing (see run.log)")
    if (case_dir / "executed.ipynb").exists():
        record.setdefault("files", {})["executed"] = "executed.ipynb"
    record.setdefault("duration_s", round(time.monotonic() - start, 3))
    if code is None or record.get("status") == "running":
        record["duration_s"] = round(time.monotonic() - start, 3)
    path.write_text(json.dumps(record, indent=2, default=str) + "\n", encoding="utf-8")
    return record


def _result(spec_name: str, record: dict[str, Any], case_dir: Path, *, kept: bool,
            stale: bool) -> CaseResult:
    check = record.get("design_check")
    return CaseResult(name=spec_name, status=str(record.get("status", "failed")),
                      error=record.get("error"), error_kind=record.get("error_kind"),
                      passed=None if not check else bool(check["passed"]), kept=kept,
                      stale=stale, case_dir=case_dir, record=record)


class _Progress:
    def __init__(self, total: int, bar: bool) -> None:
        self.bar = None
        if bar and total:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="case", desc="design reviews")

    def log(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text)
        else:
            print(f"coach-model report: {text}", file=sys.stderr, flush=True)

    def step(self) -> None:
        if self.bar is not None:
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_reports(cases_path: str | os.PathLike[str], out_dir: str | os.PathLike[str], *,
                jobs: int | None = None, overwrite: bool = False,
                timeout_s: float = DEFAULT_TIMEOUT_S, progress: bool | None = None,
                notebook: str | os.PathLike[str] = DEFAULT_NOTEBOOK) -> ReportRun:
    """Make a design-review report for every case of a CASES file, and their index.

    Parameters
    ----------
    cases_path : str or path-like
        The CASES file (``.toml`` or ``.json``; format: :mod:`coach_model.report`).
    out_dir : str or path-like
        Output directory (made if missing): ``DIR/<case>/`` per case (``report.html``,
        ``executed.ipynb``, ``case.json``, ``run.log``) and ``DIR/index.html``,
        ``DIR/index.json``.
    jobs : int, optional
        Cases run at once, each in its own process and kernel, >= 1 [-]. Default: the number
        of cores.
    overwrite : bool, optional
        Remake cases whose directory already has a ``case.json``. Default False: those are
        kept byte for byte (and listed in the rebuilt index; a changed CASES entry is flagged
        "stale").
    timeout_s : float, optional
        Hard limit on one case's run (process start, kernel, every cell, export) [s], > 0;
        also papermill's per-cell limit. A case's own ``timeout_s`` replaces it. Default 600.
    progress : bool, optional
        A tqdm progress bar (True) or one log line per case on standard error (False).
        Default None: the bar when standard error is a terminal.
    notebook : str or path-like, optional
        The notebook run for each case. Default :data:`DEFAULT_NOTEBOOK`.

    Returns
    -------
    ReportRun
        Every case's result, in the CASES file's order; ``exit_status`` 0 when every report
        was made, 1 otherwise.

    Raises
    ------
    ParameterError
        Bad input, before anything runs: the CASES file (key ``cases``: missing, malformed, no
        cases), ``notebook`` missing, ``jobs`` or ``timeout_s`` out of range, ``out_dir`` a
        file. A bad case does not raise: it is reported as failed.
    """
    from ..validation import check_int

    specs = load_cases(cases_path)
    notebook = Path(notebook)
    if not notebook.is_file():
        raise ParameterError("notebook", str(notebook), "an existing notebook file (.ipynb)")
    jobs = check_int("jobs", (os.cpu_count() or 1) if jobs is None else jobs, minimum=1,
                     maximum=256)
    if isinstance(timeout_s, bool) or not isinstance(timeout_s, int | float) \
            or not timeout_s > 0:
        raise ParameterError("timeout_s", timeout_s, "a time limit per case [s], > 0")
    out = Path(out_dir).resolve()
    if out.exists() and not out.is_dir():
        raise ParameterError("out_dir", str(out), "a directory (made if missing)")
    out.mkdir(parents=True, exist_ok=True)
    package, env_info = package_info(), environment()
    env = dict(os.environ)
    env["PLOTLY_RENDERER"] = PLOTLY_RENDERER
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = os.pathsep.join([root, *filter(None, [env.get("PYTHONPATH")])])
    if jobs > 1:
        for name in _THREAD_VARS:
            env.setdefault(name, "1")
    env_info.update({k: env[k] for k in ("PLOTLY_RENDERER", *_THREAD_VARS) if k in env})

    results: dict[str, CaseResult] = {}
    todo: list[tuple[CaseSpec, dict[str, Any], float]] = []
    for spec in specs:
        case_dir = out / spec.name
        existing = _read_record(case_dir / "case.json")
        if existing is not None and not overwrite:
            results[spec.name] = _result(spec.name, existing, case_dir, kept=True,
                                         stale=existing.get("digest") != spec.digest)
            continue
        if case_dir.exists():
            shutil.rmtree(case_dir)
        case_dir.mkdir(parents=True)
        record = {"name": spec.name, "description": spec.description, "status": "pending",
                  "error": None, "error_kind": None, "entry": spec.entry,
                  "cases_file": str(Path(cases_path).resolve()),
                  "parameters": spec.parameters, "coach": spec.coach, "digest": spec.digest,
                  "design_check": None, "package": package, "environment": dict(env_info),
                  "notebook": str(notebook.resolve()), "started_utc": _utc(), "files": {}}
        if not spec.ok:
            assert spec.error is not None
            record.update(status="failed", error_kind="parameters", error=str(spec.error),
                          error_key=spec.error.key)
            (case_dir / "case.json").write_text(json.dumps(record, indent=2, default=str)
                                                + "\n", encoding="utf-8")
            results[spec.name] = _result(spec.name, record, case_dir, kept=False, stale=False)
            continue
        limit = spec.timeout_s if "timeout_s" in spec.entry else float(timeout_s)
        record["timeout_s"] = limit
        todo.append((spec, {"case_dir": str(case_dir), "notebook": str(notebook.resolve()),
                            "timeout_s": limit, "record": record}, limit))

    show = sys.stderr.isatty() if progress is None else bool(progress)
    bar = _Progress(len(todo), show)
    for name, result in results.items():
        bar.log(f"{name}: " + ("kept (earlier report" + (", stale: its CASES entry changed"
                                                          if result.stale else "") + ")"
                               if result.kept else f"failed: {result.error}"))
    try:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(_run_one, request, env, limit): spec
                       for spec, request, limit in todo}
            for future in as_completed(futures):
                spec = futures[future]
                record = future.result()
                result = _result(spec.name, record, out / spec.name, kept=False, stale=False)
                results[spec.name] = result
                bar.step()
                bar.log(f"{spec.name}: {result.status} in {record.get('duration_s', 0):.1f} s"
                        + (f": {result.error}" if result.error else ""))
    finally:
        bar.close()
    ordered = tuple(results[spec.name] for spec in specs)
    from .index import write_index

    index = write_index(out, ordered, package=package, environment=env_info)
    return ReportRun(results=ordered, index=index, out_dir=out)
