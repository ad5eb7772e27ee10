"""The committed study summaries and the fingerprints that bind them to a run.

A *summary* is a small set of a run's files committed under ``reports/`` because the
docs quote them (:data:`SUMMARIES`): the full reproduction (``reports/full``), the
S/T-channel experiment (``bends``, the paper's future work: ``reports/future``), and any study registered here. Each
holds a ``FINGERPRINT`` (:func:`write_fingerprint`) that binds together

* ``code``: a SHA-256 over every tracked file of the checkout that can change its
  outputs (:data:`FINGERPRINTED`, plus the summary's own extra paths);
* ``summary``: a SHA-256 over the summary's own files, so a hand edit shows;
* the run's provenance as its outputs record it (``runs.parquet``'s schema metadata
  and the channel draws): ``commit``, the effective ``config`` hash, the ``scale``
  (``full`` when that hash is the checkout's default config's) and ``draws``.

:func:`check_results` refuses, before anything is copied, a results tree that is not
a full-scale run of the checkout's own default config at its HEAD with a clean working
tree, and one whose scorecard is not what the scorecard command gives for its own
inputs. :func:`problems` lists why a committed summary is not current: the code or the
summary changed since, the provenance does not bind, or (for the full reproduction,
which CI reruns) the summary's files changed after the commit its run was made at, so
no run of a commit that holds them has reproduced them yet; CI reruns it then
(``.ci/run``). The studies CI does not rerun (hours on 2 cores) are bound by their
code fingerprint, digest and provenance alone.

The repository is the working directory's checkout (or ``--repo``), never the one the
package was installed from.
"""

from __future__ import annotations

import hashlib
import shutil
import subprocess
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = [
    "FINGERPRINT",
    "FINGERPRINTED",
    "SUMMARIES",
    "Summary",
    "check_results",
    "code_fingerprint",
    "find_repo",
    "problems",
    "read_fingerprint",
    "results_provenance",
    "summary_digest",
    "update",
    "write_fingerprint",
]

#: The summary's record of what made it (not compared by the byte checks).
FINGERPRINT = "FINGERPRINT"
#: What can change an output: the package, the workflow, the default config and the
#: pinned environment (not the tests, docs, reports, CI scripts or this tooling).
FINGERPRINTED = (
    "src",
    ":(exclude)src/shcsnake_dev",
    "workflow",
    "Snakefile",
    "config/config.yaml",
    "pyproject.toml",
    "requirements.lock",
    "tools/bootstrap.sh",
)


def _straight(results: Path) -> dict[str, str]:
    import pandas as pd

    from shcsnake_dev.docblocks import straight_summary

    runs = pd.read_parquet(results / "runs.parquet")
    text = straight_summary(runs).to_csv(
        index=False, float_format="%.6g", lineterminator="\n"
    )
    return {"straight.csv": text}


@dataclass(frozen=True)
class Summary:
    """A committed summary: ``directory`` (in the repository) holds ``files`` of a
    run's ``source`` directory (relative to its results; globs allowed) and the texts
    ``derived`` computes from the results; ``code_paths`` add to :data:`FINGERPRINTED`;
    ``make`` is the command that regenerates it; ``ci_rerun``: CI reruns it when it
    is not current (else ``shcsnake docs --check`` fails)."""

    name: str
    directory: str
    files: tuple[str, ...]
    make: str
    source: str = "."
    derived: Callable[[Path], dict[str, str]] | None = None
    code_paths: tuple[str, ...] = ()
    ci_rerun: bool = False
    draws_from: str | None = None  # a claims table whose `draw` column counts draws
    extra: dict[str, Any] = field(default_factory=dict)


SUMMARIES: dict[str, Summary] = {
    s.name: s
    for s in (
        Summary(
            "full",
            "reports/full",
            (
                "fidelity.csv",
                "tables/table4.csv",
                "tables/table5.csv",
                "tables/energy.csv",
                "tables/energy.md",
                "stats/v_avg/kruskal.csv",
                "stats/v_avg/dunn.csv",
                "stats/cot/kruskal.csv",
                "stats/cot/dunn.csv",
                "replicates/claims.csv",
                "replicates/table5_spread.csv",
            ),
            make="bash .ci/full.sh --update",
            derived=_straight,
            ci_rerun=True,
            draws_from="replicates/claims.csv",
        ),
        Summary(
            "sensitivity",
            "reports/sensitivity",
            ("summary.csv", "summary.md", "claims.csv", "heatmap.png"),
            make="snakemake --cores 2 sensitivity && shcsnake docs --update results "
            "--study sensitivity",
            source="sensitivity",
            code_paths=("config/readings",),
        ),
        Summary(
            "screening",
            "reports/screening",
            (
                "design.csv",
                "points.csv",
                "morris.csv",
                "robustness.csv",
                "robustness.md",
                "summary.md",
                "mu_star.png",
            ),
            make="snakemake --cores 2 screening && shcsnake docs --update results "
            "--study screening",
            source="screening",
        ),  # fmt: skip
        Summary(
            "future",
            "reports/future",
            (
                "table.csv",
                "table.md",
                "kruskal.txt",
                "stats/*/*/*.csv",
                "figures/*.png",
            ),
            make="snakemake --cores 2 bends && shcsnake docs --update results "
            "--study future",
            source="bends",
        ),
    )
}


# ----------------------------------------------------------------------- git


def _git(repo: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["git", *args], cwd=repo, capture_output=True, text=True, check=check
    )


def find_repo(start: str | Path | None = None) -> Path:
    """The top of the git checkout holding ``start`` (default: the working directory)."""
    start = Path(start or Path.cwd())
    done = subprocess.run(
        ["git", "rev-parse", "--show-toplevel"],
        cwd=start if start.is_dir() else start.parent,
        capture_output=True,
        text=True,
    )
    top = done.stdout.strip()
    if done.returncode or not top:
        raise ValueError(f"{start} is not inside a git checkout (give --repo)")
    return Path(top)


def code_fingerprint(repo: str | Path, extra: Sequence[str] = ()) -> str:
    """SHA-256 over the path and bytes of every git-tracked file of
    :data:`FINGERPRINTED` (and ``extra``) in the checkout ``repo``, as its working
    tree holds them."""
    repo = Path(repo)
    listed = _git(repo, "ls-files", "-z", "--", *FINGERPRINTED, *extra).stdout
    h = hashlib.sha256()
    for rel in sorted(f for f in listed.split("\0") if f):
        path = repo / rel
        if path.is_file():  # not deleted in the working tree
            h.update(rel.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def _dirty(repo: Path, extra: Sequence[str] = ()) -> list[str]:
    out = _git(repo, "status", "--porcelain", "--", *FINGERPRINTED, *extra).stdout
    return [line[3:] for line in out.splitlines() if line.strip()]


def _head(repo: Path) -> str:
    return _git(repo, "rev-parse", "HEAD").stdout.strip()


# ------------------------------------------------------------------ provenance


def default_config_hash(repo: Path) -> str:
    """The effective-config hash of the checkout's own default config."""
    from shcsnake.config import config_hash, read_yaml, validate_config

    return config_hash(validate_config(read_yaml(repo / "config" / "config.yaml")))


def _default_draws(repo: Path) -> int:
    from shcsnake.config import read_yaml

    return int(read_yaml(repo / "config" / "config.yaml").get("replicates", 1))


def results_provenance(results: str | Path, summary: Summary) -> dict[str, str]:
    """commit, config and draws of a results tree, as its outputs record them."""
    import pandas as pd

    from shcsnake.aggregate import read_provenance

    results = Path(results)
    runs = results / "runs.parquet"
    if not runs.is_file():
        raise ValueError(f"{results} has no runs.parquet: not a pipeline's results")
    prov = read_provenance(runs)
    hashes = set(prov.get("run_config_hashes") or [prov.get("config_hash")])
    if len(hashes) != 1 or prov.get("config_hash") not in hashes:
        raise ValueError(
            f"{runs} mixes runs of several configs ({', '.join(map(str, hashes))})"
        )
    out = {
        "commit": str(prov.get("git_commit", "unknown")),
        "config": str(prov.get("config_hash", "unknown")),
    }
    claims = results / (summary.draws_from or "-")
    if summary.draws_from and claims.is_file():
        out["draws"] = str(pd.read_csv(claims, usecols=["draw"])["draw"].nunique())
    return out


def check_results(repo: Path, results: Path, summary: Summary) -> dict[str, str]:
    """The provenance of ``results`` if it is a full-scale run of ``repo``'s default
    config made at its HEAD, with its fingerprinted files clean; else ValueError."""
    prov = results_provenance(results, summary)
    want = default_config_hash(repo)
    if prov["config"] != want:
        raise ValueError(
            f"{results} is not a full-scale run of this checkout's default config "
            f"(its config {prov['config']}, config/config.yaml's {want}): only a full "
            "reproduction may refresh a committed summary"
        )
    prov["scale"] = "full"
    if summary.draws_from and "draws" not in prov:
        raise ValueError(f"{results} has no {summary.draws_from}")
    if "draws" in prov and int(prov["draws"]) != _default_draws(repo):
        raise ValueError(
            f"{results} holds {prov['draws']} channel draws, the default config "
            f"{_default_draws(repo)}"
        )
    head = _head(repo)
    if prov["commit"] != head:
        raise ValueError(
            f"{results} was made at commit {prov['commit'][:12]}, this checkout is at "
            f"{head[:12]}: rerun it here"
        )
    dirty = _dirty(repo, summary.code_paths)
    if dirty:
        raise ValueError(
            "the checkout's code has uncommitted changes (" + ", ".join(dirty[:5])
            + "): commit them, then run again, so the commit names the code"
        )  # fmt: skip
    if summary.name == "full":
        _check_scorecard(repo, results, repo / "config" / "config.yaml")
    return prov


def _check_scorecard(repo: Path, results: Path, config: Path) -> None:
    """fidelity.csv must be what `shcsnake scorecard` gives for the results' inputs."""
    import tempfile

    from shcsnake.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        code = main(
            [
                "scorecard",
                "--results",
                str(results),
                "--replicates",
                str(results / "replicates" / "claims.csv"),
                "--config",
                str(config),
                "--out",
                str(Path(tmp) / "fidelity.md"),
            ]
        )
        ok = (
            code == 0
            and (Path(tmp) / "fidelity.csv").read_bytes()
            == (results / "fidelity.csv").read_bytes()
        )
    if not ok:
        raise ValueError(
            f"{results}/fidelity.csv is not what the scorecard gives for the results' "
            "own inputs: it was edited, or made by other code"
        )


# ---------------------------------------------------------------- fingerprints


def _summary_files(directory: Path) -> list[Path]:
    return sorted(
        p for p in directory.rglob("*") if p.is_file() and p.name != FINGERPRINT
    )


def summary_digest(directory: str | Path) -> str:
    """SHA-256 over the relative path and bytes of every file of a summary."""
    directory = Path(directory)
    h = hashlib.sha256()
    for p in _summary_files(directory):
        h.update(p.relative_to(directory).as_posix().encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def write_fingerprint(
    repo: Path, summary: Summary, provenance: dict[str, str], directory: Path | None
) -> dict[str, str]:
    """Record the code, the summary's bytes and the run's provenance."""
    from shcsnake.io import write_text_atomic

    directory = directory or repo / summary.directory
    record = {
        "code": code_fingerprint(repo, summary.code_paths),
        "summary": summary_digest(directory),
        **provenance,
    }
    text = "".join(f"{k}: {v}\n" for k, v in record.items())
    write_text_atomic(directory / FINGERPRINT, text)
    return record


def read_fingerprint(directory: str | Path) -> dict[str, str]:
    """The ``key: value`` record of a summary's FINGERPRINT ({} if there is none)."""
    path = Path(directory) / FINGERPRINT
    if not path.is_file():
        return {}
    out = {}
    for line in path.read_text().splitlines():
        key, sep, value = line.partition(": ")
        if sep:
            out[key.strip()] = value.strip()
    return out


def problems(repo: Path, summary: Summary, directory: Path | None = None) -> list[str]:
    """Why the committed summary is not current (empty: it is), one line each; a line
    starting ``unverified:`` (a summary CI reruns, ``ci_rerun``) means only that no
    run of a commit holding the summary has reproduced it yet."""
    directory = directory or repo / summary.directory
    rec = read_fingerprint(directory)
    if not directory.is_dir():
        return [f"{summary.directory} does not exist: {summary.make}"]
    if not rec:
        return [f"{summary.directory} has no {FINGERPRINT}: {summary.make}"]
    out = []
    if rec.get("code") != code_fingerprint(repo, summary.code_paths):
        out.append(
            f"the code changed since {summary.directory} was made: {summary.make}"
        )
    if rec.get("summary") != summary_digest(directory):
        out.append(f"{summary.directory}'s files were edited after its run")
    if rec.get("config") != default_config_hash(repo) or rec.get("scale") != "full":
        out.append(
            f"{summary.directory} is not a full-scale run of config/config.yaml "
            f"(config {rec.get('config')}, scale {rec.get('scale')})"
        )
    if summary.draws_from and rec.get("draws") != str(_default_draws(repo)):
        out.append(f"{summary.directory} holds {rec.get('draws')} draws")
    commit = rec.get("commit", "")
    known = _git(repo, "merge-base", "--is-ancestor", commit, "HEAD", check=False)
    if not commit or known.returncode != 0:
        out.append(
            f"{summary.directory} was made at commit {commit[:12] or '?'}, which "
            "this checkout's history does not hold"
        )
    elif summary.ci_rerun:
        # only a summary CI reruns can be reproduced at a commit that holds it; a
        # study too costly for CI is bound by its code, digest and provenance alone
        changed = _git(
            repo,
            "diff",
            "--name-only",
            commit,
            "--",
            summary.directory,
            f":(exclude){summary.directory}/{FINGERPRINT}",
        ).stdout.split()
        if changed:
            out.append(
                f"unverified: {summary.directory} changed after its run's commit "
                f"{commit[:12]} ({len(changed)} files); a rerun must reproduce it"
            )
    return out


def update(
    repo: Path, results: Path, summary: Summary, directory: Path | None = None
) -> list[Path]:
    """Refresh ``summary`` from a checked run's ``results`` (:func:`check_results`):
    copy its files (removing those no longer produced), derive the rest, write the
    FINGERPRINT; return the files written. With ``directory`` set, skip the checks
    and write there (a scratch copy to compare with the committed one)."""
    from shcsnake.io import write_text_atomic

    prov = check_results(repo, results, summary) if directory is None else {}
    directory = directory or repo / summary.directory
    source = results / summary.source
    picked = sorted(
        {p for pat in summary.files for p in source.glob(pat) if p.is_file()}
    )
    missing = [pat for pat in summary.files if not any(source.glob(pat))]
    if missing:
        raise ValueError(f"{source} has no {', '.join(missing)}")
    keep = {p.relative_to(source) for p in picked}
    derived = summary.derived(results) if summary.derived else {}
    keep |= {Path(rel) for rel in derived}
    if directory.is_dir():
        for old in _summary_files(directory):
            if old.relative_to(directory) not in keep:
                old.unlink()
    out = []
    for p in picked:
        dst = directory / p.relative_to(source)
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(p, dst)
        out.append(dst)
    for rel, text in derived.items():
        write_text_atomic(directory / rel, text)
        out.append(directory / rel)
    if prov:
        write_fingerprint(repo, summary, prov, directory)
    return out
