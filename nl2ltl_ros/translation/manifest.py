"""The manifest next to a saved model: what it translates and how it was made.

``nl2ltl_manifest.json`` records the domain, label type, base model, the label
codec, the training data's hash and the training metrics.  It is what makes a
``save_pretrained`` folder a translator: :class:`~.translator.Translator`
refuses a folder without a valid one.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .results import ModelLoadError

MANIFEST_NAME = "nl2ltl_manifest.json"
FORMAT_VERSION = 1


@dataclass
class Manifest:
    domain: str
    labels: str
    base_model: str
    codec: dict
    max_label_tokens: int
    max_source_tokens: int
    data: dict = field(default_factory=dict)      # file, sha256, rows
    training: dict = field(default_factory=dict)  # steps, seconds, loss, status, config
    format_version: int = FORMAT_VERSION
    input_normalization: str = ""                 # text_normalization scheme used in training
    calibration: dict = field(default_factory=dict)  # temperature, risk-coverage (see calibration.py)

    def write(self, model_dir: Path) -> Path:
        path = Path(model_dir) / MANIFEST_NAME
        path.write_text(json.dumps(asdict(self), indent=2, sort_keys=True) + "\n", encoding="utf-8")
        return path

    @classmethod
    def read(cls, model_dir: Path) -> "Manifest":
        path = Path(model_dir) / MANIFEST_NAME
        if not path.is_file():
            raise ModelLoadError(f"{model_dir} has no {MANIFEST_NAME}: not a model trained by nl2ltl-ros train")
        try:
            raw = json.loads(path.read_text(encoding="utf-8"))
            if raw.get("format_version") != FORMAT_VERSION:
                raise ValueError(f"format_version {raw.get('format_version')!r}, expected {FORMAT_VERSION}")
            return cls(**raw)
        except (ValueError, TypeError) as e:
            raise ModelLoadError(f"{path} is not a valid manifest: {e}") from e


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()
