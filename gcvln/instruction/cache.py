"""On-disk cache of decomposed instructions, keyed by instruction, model and prompt version.

Only validated graphs are written (the caller stores nothing else); an entry that is too
large, too deeply nested or not a valid graph is a miss, never an error.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import tempfile
from pathlib import Path

from gcvln.errors import InstructionError
from gcvln.instruction.graph import InstructionGraph
from gcvln.instruction.reply_limits import loads_bounded

log = logging.getLogger(__name__)

DEFAULT_CACHE_DIR = Path("~/.cache/gcvln/decompose")
MAX_ENTRY_BYTES = 256 * 1024  # far above any real graph; larger files are not read


class GraphCache:
    """One JSON file per (instruction, model, prompt version); unreadable entries are misses."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory.expanduser()

    def key(self, instruction: str, model: str, prompt_version: str) -> str:
        payload = json.dumps([" ".join(instruction.split()), model, prompt_version])
        return hashlib.sha256(payload.encode("utf-8")).hexdigest()

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> InstructionGraph | None:
        path = self._path(key)
        try:
            if path.stat().st_size > MAX_ENTRY_BYTES:
                raise ValueError(f"larger than {MAX_ENTRY_BYTES} bytes")
            data = loads_bounded(path.read_text(encoding="utf-8"))
            return InstructionGraph.from_json(data["graph"])
        except FileNotFoundError:
            return None
        except (OSError, ValueError, KeyError, TypeError, InstructionError) as exc:
            log.warning("ignoring unreadable cache entry %s: %s", path, exc)
            return None

    def put(self, key: str, instruction: str, model: str, graph: InstructionGraph) -> None:
        """Store a validated graph; the instruction is kept for people reading the file."""
        path = self._path(key)
        record = {"instruction": instruction, "model": model, "graph": graph.to_json()}
        tmp = ""
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            # write then rename, so a concurrent reader never sees half a file
            fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump(record, handle)
            os.replace(tmp, path)
        except OSError as exc:
            log.warning("could not write cache entry %s: %s", path, exc)
            if tmp:  # a half-written file is never left behind
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
