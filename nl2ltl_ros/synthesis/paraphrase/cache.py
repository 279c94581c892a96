"""On-disk cache of LLM replies: what makes long paraphrasing runs resumable.

One JSON file per request, named by the SHA-256 of everything that determines
the reply (endpoint, model, temperature, prompt), written atomically (temp
file + rename), so an interrupted run loses at most the request in flight and
a rerun pays only for what is missing.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Optional


class ReplyCache:
    def __init__(self, directory: Path):
        self.dir = Path(directory)

    @staticmethod
    def key(**parts: object) -> str:
        blob = json.dumps(parts, sort_keys=True, ensure_ascii=False)
        return hashlib.sha256(blob.encode("utf-8")).hexdigest()

    def _path(self, key: str) -> Path:
        return self.dir / key[:2] / f"{key}.json"

    def get(self, key: str) -> Optional[list[str]]:
        p = self._path(key)
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        outputs = data.get("outputs") if isinstance(data, dict) else None
        if isinstance(outputs, list) and all(isinstance(o, str) for o in outputs):
            return outputs
        return None

    def put(self, key: str, outputs: list[str], **meta: object) -> None:
        p = self._path(key)
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=".tmp-", suffix=".json")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump({"outputs": outputs, **meta}, fh, ensure_ascii=False)
        os.replace(tmp, p)

    def __len__(self) -> int:
        return sum(1 for _ in self.dir.glob("*/*.json")) if self.dir.is_dir() else 0
