"""``shcsnake docs``: the committed summaries under reports/ and the docs' blocks.

    shcsnake docs                        # rewrite the generated blocks from reports/
    shcsnake docs --check                # CI: exit 1 if a block or a summary is stale
    shcsnake docs --fingerprint          # exit 0 iff reports/full is current, verified
    shcsnake docs --update results       # after a full run at HEAD: refresh reports/full
    shcsnake docs --update results --study future

The repository is the working directory's git checkout (or ``--repo``), not the one
the package was installed from. See :mod:`shcsnake_dev.summaries` and
:mod:`shcsnake_dev.docblocks`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shcsnake.cli import UsageError

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    from shcsnake_dev.summaries import SUMMARIES

    p = subparsers.add_parser(
        "docs",
        help="write (or check) the docs' generated numbers from reports/",
        description="Rewrite the generated blocks of README.md and docs/fidelity.md "
        "from the committed summaries under reports/; with --update, first refresh a "
        "summary from a full-scale run's results (made at this checkout's HEAD with "
        "its default config; anything else is refused); with --check, change "
        "nothing and exit 1 when a block or a summary is stale; with --fingerprint, "
        "exit 0 only when a summary is current and a run of a commit holding it has "
        "reproduced it (CI reruns the full reproduction otherwise).",
    )
    p.add_argument(
        "--update",
        metavar="RESULTS",
        help="a full-scale run's results directory to refresh the summary from",
    )
    p.add_argument(
        "--study",
        choices=sorted(SUMMARIES),
        default="full",
        help="which committed summary --update or --fingerprint means (default: full)",
    )
    p.add_argument(
        "--repo",
        metavar="DIR",
        help="the checkout (default: the git checkout of the working directory)",
    )
    p.add_argument(
        "--check", action="store_true", help="exit 1 if any block or summary is stale"
    )
    p.add_argument(
        "--fingerprint",
        action="store_true",
        help="exit 0 iff the summary is current and verified, else 1 with the reasons",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake_dev import summaries
    from shcsnake_dev.docblocks import DOCS, stale_blocks, write_blocks

    if sum(map(bool, (args.check, args.update, args.fingerprint))) > 1:
        raise UsageError("--check, --update and --fingerprint exclude each other")
    try:
        repo = summaries.find_repo(args.repo)
    except ValueError as exc:
        raise UsageError(f"--repo: {exc}") from None
    study = summaries.SUMMARIES[args.study]
    if args.fingerprint:
        found = summaries.problems(repo, study)
        for line in found:
            print(f"docs: {line}")
        if not found:
            print(
                f"docs: {study.directory} is current and was reproduced at its commit"
            )
        return 1 if found else 0
    if args.update:
        results = Path(args.update)
        if not results.is_dir():
            raise UsageError(f"--update: no such directory: {results}")
        try:
            summaries.update(repo, results.resolve(), study)
        except ValueError as exc:
            raise UsageError(f"--update: {exc}") from None
        print(f"docs: refreshed {study.directory} and its FINGERPRINT from {results}")
    summary = repo / "reports" / "full"
    files = [repo / f for f in DOCS]
    if args.check:
        bad = 0
        for path, name in stale_blocks(files, summary):
            print(f"stale: {path.relative_to(repo)} block '{name}'", file=sys.stderr)
            bad += 1
        for s in summaries.SUMMARIES.values():
            for line in summaries.problems(repo, s):
                if line.startswith("unverified:") and s.ci_rerun:
                    print(f"docs: {line} (CI reruns it)")
                    continue
                print(f"stale: {line}", file=sys.stderr)
                bad += 1
        if bad:
            print("run `shcsnake docs` to rewrite the blocks; regenerate a stale summary "
                  "with the command named")  # fmt: skip
            return 1
        print("docs: every generated block and committed summary is current")
        return 0
    changed = write_blocks(files, summary)
    print(f"docs: rewrote {len(changed)} file(s) from {repo / 'reports'}")
    return 0
