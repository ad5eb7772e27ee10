"""Compare two results trees file by file: the check before and after a refactor.

    python tools/compare_results.py BEFORE/results AFTER/results

Every file is compared byte for byte. A parquet file whose bytes differ is compared
again as data (frame and schema equal, and its key-value metadata equal except the
provenance's ``git_commit``, which names the commit that made it): such a file is
reported as "data-identical". Prints one line per differing file and a summary; exits
0 when every file is byte- or data-identical and both trees hold the same files, else 1.
Job logs and Snakemake's benchmark records are not results and are not looked at.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def _parquet_equal(a: Path, b: Path) -> bool:
    import pandas as pd
    import pyarrow.parquet as pq

    fa, fb = pd.read_parquet(a), pd.read_parquet(b)
    if not fa.equals(fb) or list(fa.dtypes) != list(fb.dtypes):
        return False
    ma, mb = (dict(pq.read_schema(p).metadata or {}) for p in (a, b))
    for m in (ma, mb):
        m.pop(b"ARROW:schema", None)
        if b"shcsnake" in m:
            prov = json.loads(m[b"shcsnake"])
            prov.pop("git_commit", None)
            m[b"shcsnake"] = json.dumps(prov, sort_keys=True).encode()
    return ma == mb


def compare(before: Path, after: Path) -> tuple[int, int, list[str]]:
    """(byte-identical, data-identical, differences) of two results trees."""
    files_a = {p.relative_to(before) for p in before.rglob("*") if p.is_file()}
    files_b = {p.relative_to(after) for p in after.rglob("*") if p.is_file()}
    out = [f"only in {before}: {f}" for f in sorted(files_a - files_b)]
    out += [f"only in {after}: {f}" for f in sorted(files_b - files_a)]
    same = data = 0
    for f in sorted(files_a & files_b):
        if (before / f).read_bytes() == (after / f).read_bytes():
            same += 1
        elif f.suffix == ".parquet" and _parquet_equal(before / f, after / f):
            data += 1
        else:
            out.append(f"differs: {f}")
    return same, data, out


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    before, after = map(Path, argv)
    for d in (before, after):
        if not d.is_dir():
            print(f"compare_results: no such directory: {d}", file=sys.stderr)
            return 2
    same, data, diffs = compare(before, after)
    for line in diffs:
        print(line)
    print(
        f"{same} byte-identical, {data} data-identical (parquet, provenance commit "
        f"aside), {len(diffs)} different or missing"
    )
    return 1 if diffs else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
