"""Perception report: the library (and --scenarios DIR) under each detector preset.

Per preset: SR and SPL over the scenarios meant to reach their goal, the failure causes
(`failure.cause` when a result has one, else `stop_reason`), and the detector's measured recall
and precision per class pooled over the same runs (result.json `detector_stats`).

    python benchmarks/perception_report.py --seeds 1 --workers 2 [--scenarios DIR]
        [--presets ideal,typical] [--reuse typical=runs/suite-x]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def failure_cause(row: dict[str, Any]) -> str:
    failure = row.get("failure")
    if isinstance(failure, dict) and failure.get("cause"):
        return str(failure["cause"])
    if "error" in row:
        return "crash"
    return str(row.get("stop_reason", "unknown"))


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """SR, SPL, failure causes and per-class detector counts of one preset's runs."""
    meant = [r for r in rows if (r.get("expect") or {}).get("success", True) is not False]
    ok = [r for r in meant if r.get("success")]
    causes = Counter(failure_cause(r) for r in meant if not r.get("success"))
    per_class: dict[str, Counter[str]] = {}
    for r in rows:
        stats = r.get("detector_stats") or {}
        for name, c in (stats.get("per_class") or {}).items():
            per_class.setdefault(name, Counter()).update(
                {k: int(c.get(k, 0)) for k in ("tp", "fn", "fp")}
            )
    return {
        "runs": len(rows),
        "meant": len(meant),
        "sr": len(ok) / len(meant) if meant else float("nan"),
        "spl": sum(float(r.get("spl") or 0.0) for r in meant) / len(meant) if meant else 0.0,
        "causes": dict(causes.most_common()),
        "per_class": per_class,
    }


def _rate(a: int, b: int) -> str:
    return f"{a / b:.2f}" if b else "-"


def render(summaries: dict[str, dict[str, Any]]) -> str:
    lines = ["| preset | runs | SR | SPL | failure causes |", "|---|---|---|---|---|"]
    for preset, s in summaries.items():
        causes = ", ".join(f"{k} {v}" for k, v in s["causes"].items()) or "-"
        lines.append(f"| {preset} | {s['meant']} | {s['sr']:.2f} | {s['spl']:.2f} | {causes} |")
    classes = sorted({c for s in summaries.values() for c in s["per_class"]})
    lines += ["", "Detector recall / precision per class (TP, FN, FP pooled over the runs):", ""]
    lines.append("| class | " + " | ".join(summaries) + " |")
    lines.append("|---|" + "---|" * len(summaries))
    for name in classes:
        cells = []
        for s in summaries.values():
            c = s["per_class"].get(name, Counter())
            tp, fn, fp = c["tp"], c["fn"], c["fp"]
            cells.append(f"{_rate(tp, tp + fn)} / {_rate(tp, tp + fp)}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run_preset(paths: list[Path], preset: str, seeds: int, workers: int, out: Path) -> list[dict]:
    from testbench.runner.suite.run import run_suite

    summary = run_suite(
        paths,
        out / preset,
        workers=workers,
        seeds=seeds,
        overrides=[f"sensors.detector.preset={preset}"],
        record=False,
    )
    return list(summary.runs)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=Path, action="append", default=[])
    parser.add_argument("--presets", default="ideal,typical,harsh")
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "perception-report")
    parser.add_argument("--json", type=Path, help="also write the summaries here")
    parser.add_argument(
        "--reuse",
        action="append",
        default=[],
        metavar="PRESET=DIR",
        help="take a preset's runs from a finished `testbench suite` (DIR/summary.json)",
    )
    args = parser.parse_args(argv)
    folders = [ROOT / "scenarios", *args.scenarios]
    paths = sorted({p for d in folders for p in Path(d).glob("*.yaml")})
    if not paths:
        print("no scenario files found", file=sys.stderr)
        return 2
    reuse = dict(item.split("=", 1) for item in args.reuse if "=" in item)
    summaries = {}
    for preset in [p.strip() for p in args.presets.split(",") if p.strip()]:
        if preset not in ("ideal", "typical", "harsh"):
            print(f"unknown preset '{preset}'", file=sys.stderr)
            return 2
        if preset in reuse:
            stored = json.loads((Path(reuse[preset]) / "summary.json").read_text())
            rows = list(stored.get("runs", []))
        else:
            rows = run_preset(paths, preset, args.seeds, args.workers, args.out)
        summaries[preset] = summarise(rows)
    print(render(summaries))
    if args.json:
        args.json.write_text(json.dumps(summaries, indent=2, default=dict) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
