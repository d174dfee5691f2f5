"""On-disk cache of decomposed instructions, keyed by instruction, model and prompt version."""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
from pathlib import Path

from gcvln.errors import InstructionError
from gcvln.instruction.graph import InstructionGraph

log = logging.getLogger(__name__)

DEFAULT_CACHE_DIR = Path("~/.cache/gcvln/decompose")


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
            data = json.loads(path.read_text(encoding="utf-8"))
            return InstructionGraph.from_json(data["graph"])
        except FileNotFoundError:
            return None
        except (OSError, ValueError, KeyError, TypeError, InstructionError) as exc:
            log.warning("ignoring unreadable cache entry %s: %s", path, exc)
            return None

    def put(self, key: str, instruction: str, model: str, graph: InstructionGraph) -> None:
        path = self._path(key)
        record = {"instruction": instruction, "model": model, "graph": graph.to_json()}
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            # write then rename, so a concurrent reader never sees half a file
            fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump(record, handle)
            os.replace(tmp, path)
        except OSError as exc:
            log.warning("could not write cache entry %s: %s", path, exc)
