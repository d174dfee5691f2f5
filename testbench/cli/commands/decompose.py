"""`testbench decompose`: an instruction (or a JSONL file of them) -> the paper's stage JSON."""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, TextIO

from gcvln.errors import ConfigError, DecomposerError, GcvlnError
from gcvln.instruction import DECOMPOSER_KINDS, Decomposer, make_decomposer
from testbench.errors import BadInputError, MissingDependencyError

NAME = "decompose"
HELP = "decompose an instruction into stages (the paper's JSON)"
ORDER = 40

log = logging.getLogger(__name__)

_PROGRESS_MIN_LINES = 200
_PROGRESS_EVERY_S = 2.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("text", nargs="?", metavar="TEXT", help="the instruction (quote it)")
    parser.add_argument(
        "--decomposer",
        choices=DECOMPOSER_KINDS,
        default="rules",
        help="rules (offline, default) or llm (OpenAI-compatible API: GCVLN_LLM_BASE_URL,"
        " GCVLN_LLM_MODEL, GCVLN_LLM_API_KEY)",
    )
    parser.add_argument(
        "--jsonl",
        type=Path,
        metavar="IN",
        help="decompose every line of IN (JSON objects with an 'instruction' field; - for stdin)",
    )
    parser.add_argument("--out", type=Path, metavar="OUT", help="write the JSONL output here")
    parser.add_argument(
        "--fallback",
        action="store_true",
        help="with --decomposer llm: use the rule decomposer when the LLM fails",
    )
    parser.add_argument(
        "--pretty",
        action="store_true",
        help="indent the JSON (one instruction; `testbench plan --graph FILE` reads it as it is)",
    )
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="with --decomposer llm: do not read or write the cache",
    )
    parser.add_argument(
        "--deadline-s",
        type=float,
        metavar="S",
        help="with --decomposer llm: give up on the LLM after S seconds per instruction,"
        " all attempts included (default GCVLN_LLM_DEADLINE_S; each request is also bounded"
        " by GCVLN_LLM_TIMEOUT_S)",
    )


def run(args: argparse.Namespace) -> int:
    if (args.text is None) == (args.jsonl is None):
        raise BadInputError("give either TEXT or --jsonl IN (not both, not neither)")
    if args.out is not None and args.jsonl is None:
        raise BadInputError("--out goes with --jsonl")
    if args.pretty and args.jsonl is not None:
        raise BadInputError("--pretty goes with one TEXT (--jsonl writes one object per line)")
    decomposer = _build(args)
    if args.text is not None:
        row = decompose_one(decomposer, args.text)
        print(json.dumps(row, ensure_ascii=False, indent=2 if args.pretty else None))
        return 2 if row["error"] else 0
    lines = _read_lines(args.jsonl)
    if args.out is None:
        _write_batch(decomposer, lines, sys.stdout)
    else:
        try:
            with args.out.open("w", encoding="utf-8") as handle:
                _write_batch(decomposer, lines, handle)
        except OSError as exc:
            raise BadInputError(f"cannot write {args.out}: {exc.strerror}") from None
    return 0


def _build(args: argparse.Namespace) -> Decomposer:
    options: dict[str, Any] = {}
    if args.decomposer == "llm":
        if args.fallback:
            options["fallback_to_rules"] = True
        if args.no_cache:
            options["use_cache"] = False
        if args.deadline_s is not None:
            options["deadline_s"] = args.deadline_s
    elif args.fallback or args.no_cache or args.deadline_s is not None:
        raise BadInputError("--fallback, --no-cache and --deadline-s go with --decomposer llm")
    try:
        return make_decomposer(args.decomposer, **options)
    except ConfigError as exc:
        raise BadInputError(str(exc)) from None
    except DecomposerError as exc:  # httpx missing: the message names the pip command
        raise MissingDependencyError(str(exc)) from None


def decompose_one(decomposer: Decomposer, text: Any) -> dict[str, Any]:
    """{"instruction", "graph", "error"} for one instruction; never raises for bad text."""
    try:
        graph = decomposer.decompose(text)
    except GcvlnError as exc:
        return {"instruction": text, "graph": None, "error": str(exc)}
    except Exception as exc:  # a bug must not end a batch; it is logged with its traceback
        log.exception("decomposer crashed on %r", text)
        return {"instruction": text, "graph": None, "error": f"internal error: {exc!r}"}
    return {"instruction": text, "graph": graph.to_json(), "error": None}


def _read_lines(path: Path) -> list[str]:
    if str(path) == "-":
        return sys.stdin.read().splitlines()
    try:
        return path.read_text(encoding="utf-8", errors="replace").splitlines()
    except FileNotFoundError:
        raise BadInputError(f"{path}: no such file") from None
    except OSError as exc:
        raise BadInputError(f"{path}: cannot read: {exc.strerror}") from None


def _parse_line(number: int, line: str) -> tuple[Any, str | None]:
    """(instruction, None) or (whatever instruction there is, the reason the line is bad)."""
    if not line.strip():
        return None, f"line {number}: empty line"
    try:
        data = json.loads(line)
    except json.JSONDecodeError as exc:
        return None, f"line {number}: not JSON ({exc.msg})"
    if not isinstance(data, dict):
        return None, f"line {number}: expected a JSON object, got {type(data).__name__}"
    if "instruction" not in data:
        return None, f"line {number}: no 'instruction' field"
    if not isinstance(data["instruction"], str):
        return data["instruction"], f"line {number}: 'instruction' is not a string"
    return data["instruction"], None


def decompose_lines(decomposer: Decomposer, lines: Iterable[str]) -> Iterator[dict[str, Any]]:
    """One output row per input line, in order; bad lines carry their own error."""
    for number, line in enumerate(lines, start=1):
        instruction, problem = _parse_line(number, line)
        if problem is not None:
            yield {"instruction": instruction, "graph": None, "error": problem}
            continue
        row = decompose_one(decomposer, instruction)
        if row["error"]:
            row["error"] = f"line {number}: {row['error']}"
        yield row


def _write_batch(decomposer: Decomposer, lines: list[str], out: TextIO) -> None:
    total = len(lines)
    show = total >= _PROGRESS_MIN_LINES
    start = last = time.monotonic()
    errors = 0
    for done, row in enumerate(decompose_lines(decomposer, lines), start=1):
        out.write(json.dumps(row, ensure_ascii=False) + "\n")
        errors += bool(row["error"])
        now = time.monotonic()
        if show and (now - last >= _PROGRESS_EVERY_S or done == total):
            last = now
            rate = done / max(now - start, 1e-9)
            print(
                f"decompose: {done}/{total} lines, {errors} errors, {rate:.0f} lines/s",
                file=sys.stderr,
                flush=True,
            )
    out.flush()
