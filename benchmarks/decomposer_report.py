"""Rule decomposer on real VLN instructions: error rate, distributions, agreement with FGR2R.

Usage: .venv/bin/python benchmarks/decomposer_report.py [--data DIR] [--json]
DIR defaults to ../shared/data relative to the repository; the report skips (exit 0)
when it is absent. Nothing from the data is written anywhere: figures only.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import time
from pathlib import Path
from typing import Any

from gcvln.errors import GcvlnError, InstructionError
from gcvln.instruction import InstructionGraph, make_decomposer

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DATA = REPO_ROOT.parent / "shared" / "data"
CORPUS = ("r2r_train.jsonl", "r2r_val_seen.jsonl", "reverie_val_seen.jsonl")
FGR2R = "fgr2r_val_seen.jsonl"


def _instructions(path: Path) -> list[dict[str, Any]]:
    with path.open(encoding="utf-8") as handle:
        return [json.loads(line) for line in handle if line.strip()]


def measure(data_dir: Path, kind: str = "rules") -> dict[str, Any] | None:
    """Every figure of the report as one dict; None when the data directory is absent."""
    files = [data_dir / name for name in CORPUS]
    if not all(f.is_file() for f in files):
        return None
    decomposer = make_decomposer(kind)
    stage_counts: collections.Counter[int] = collections.Counter()
    directions: collections.Counter[str] = collections.Counter()
    relations: collections.Counter[str] = collections.Counter()
    optional: collections.Counter[str] = collections.Counter()
    no_stage = 0
    other_errors: collections.Counter[str] = collections.Counter()
    total = 0
    per_file: dict[str, float] = {}
    start = time.perf_counter()
    for path in files:
        rows = _instructions(path)
        file_errors = 0
        for row in rows:
            total += 1
            try:
                graph = decomposer.decompose(row["instruction"])
            except InstructionError as exc:
                if "no movement or destination" in str(exc):
                    no_stage += 1
                    file_errors += 1
                else:
                    other_errors[str(exc)[:60]] += 1
                continue
            except Exception as exc:  # a crash is a bug: count it, do not hide it
                other_errors[f"{type(exc).__name__}: {exc}"[:60]] += 1
                continue
            _count(graph, stage_counts, directions, relations, optional)
        per_file[path.stem] = round(file_errors / max(len(rows), 1), 4)
    elapsed_s = time.perf_counter() - start
    report: dict[str, Any] = {
        "instructions": total,
        "no_stage_rate": round(no_stage / max(total, 1), 4),
        "no_stage_rate_per_file": per_file,
        "other_errors": sum(other_errors.values()),
        "other_error_examples": dict(other_errors.most_common(5)),
        "stage_counts": dict(sorted(stage_counts.items())),
        "directions": dict(directions.most_common()),
        "relations": dict(relations.most_common()),
        "optional_keys": dict(optional.most_common()),
        "decompose_per_s": round(total / elapsed_s, 1),
    }
    fgr2r = data_dir / FGR2R
    if fgr2r.is_file():
        report.update(_fgr2r_agreement(decomposer, _instructions(fgr2r)))
    return report


def _count(
    graph: InstructionGraph,
    stage_counts: collections.Counter[int],
    directions: collections.Counter[str],
    relations: collections.Counter[str],
    optional: collections.Counter[str],
) -> None:
    stage_counts[len(graph.stages)] += 1
    for stage in graph.stages:
        directions[stage.direction.value] += 1
        if stage.distance_m is not None:
            optional["distance"] += 1
        if stage.turn_deg is not None:
            optional["turn"] += 1
        for node in stage.nodes:
            relations[node.relation.value] += 1
            if node.ordinal is not None:
                optional["ordinal"] += 1
            if node.room:
                optional["room"] += 1


def _fgr2r_agreement(decomposer: Any, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Mean absolute difference between our stage count and FGR2R's sub-instruction count."""
    diffs: list[int] = []
    signed: list[int] = []
    for row in rows:
        try:
            stages = len(decomposer.decompose(row["instruction"]).stages)
        except GcvlnError:
            stages = 0
        reference = len(row["sub_instructions"])
        diffs.append(abs(stages - reference))
        signed.append(stages - reference)
    n = max(len(diffs), 1)
    return {
        "fgr2r_pairs": len(diffs),
        "fgr2r_stage_mad": round(sum(diffs) / n, 3),
        "fgr2r_stage_bias": round(sum(signed) / n, 3),
        "fgr2r_exact_rate": round(sum(1 for d in diffs if d == 0) / n, 3),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="data directory")
    parser.add_argument("--decomposer", default="rules", choices=("rules", "llm"))
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    report = measure(args.data, args.decomposer)
    if report is None:
        print(f"skipped: no corpus under {args.data}", file=sys.stderr)
        return 0
    if args.json:
        print(json.dumps(report, sort_keys=True))
        return 0
    for key, value in report.items():
        print(f"{key:<24} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
