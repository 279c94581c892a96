"""The demo's embedded drone model: synthesize data offline, train once, cache.

Everything comes from what the package ships (``config/domains/drone.yaml`` and
the offline synthesis pipeline) — never ``../shared``.  The model lives under
``user_cache_dir()/models/<domain>-embedded`` with a ``demo_model.json`` stamp
written last, so an interrupted training is redone, not half-used.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..resources import default_model_dir, user_cache_dir  # noqa: F401 - default_model_dir re-exported

STAMP = "demo_model.json"
# No wall-clock budget by default: the model trains to ``train``'s own step budget (best
# validation checkpoint, early stopping), so its quality does not depend on what else the
# machine is doing.  ``--max-minutes`` still caps it for a caller who needs a deadline.
DEFAULT_MAX_MINUTES: Optional[float] = None


def torch_threads() -> Optional[int]:
    """1 thread when other jobs load the CPU (OpenMP threads that wait on each other lose
    most of their time slices there), else torch's default."""
    import os

    try:
        busy = os.getloadavg()[0] > 0.5 * (os.cpu_count() or 1)
    except OSError:
        busy = False
    return 1 if busy else None


def train_config(**kw):
    """TrainConfig with ``num_threads`` where the translator supports it."""
    import dataclasses

    from ..translation import TrainConfig

    if "num_threads" in {f.name for f in dataclasses.fields(TrainConfig)}:
        kw.setdefault("num_threads", torch_threads())
    return TrainConfig(**kw)




def is_ready(model_dir: Path) -> bool:
    return (Path(model_dir) / STAMP).is_file()


@dataclass
class ModelReport:
    model_dir: Path
    trained: bool  # False when the cached model was used
    rows: int = 0
    synth_seconds: float = 0.0
    train_seconds: float = 0.0
    steps: Optional[int] = None


def ensure_model(domain: str = "drone", model_dir: Optional[Path] = None, *,
                 max_minutes: Optional[float] = DEFAULT_MAX_MINUTES, max_steps: Optional[int] = None,
                 per_sentence: int = 10, force: bool = False, progress: bool = True,
                 log=print) -> ModelReport:
    """Return a ready model folder, synthesizing and training it first if needed."""
    model_dir = Path(model_dir) if model_dir else default_model_dir(domain)
    if is_ready(model_dir) and not force:
        return ModelReport(model_dir, trained=False)
    from ..domain import load_domain
    from ..synthesis import SynthesisConfig, synthesize, write_jsonl
    from ..translation import train

    data = user_cache_dir() / "data" / f"{domain}-synthetic.jsonl"
    t0 = time.perf_counter()
    log(f"[1/2] synthesizing {domain} training data (offline, rule paraphrases) -> {data}")
    rows, _report = synthesize(load_domain(domain), SynthesisConfig(paraphraser="rules",
                                                                    per_sentence=per_sentence, seed=0),
                               progress=progress)
    data.parent.mkdir(parents=True, exist_ok=True)
    write_jsonl(rows, data)
    t1 = time.perf_counter()
    log(f"      {len(rows)} sentences in {t1 - t0:.0f} s")
    limits = ([f"at most {max_minutes:g} min"] if max_minutes else []) + ([f"{max_steps} steps"] if max_steps else [])
    log("[2/2] training the embedded model (" + (", ".join(limits) or "until validation stops improving")
        + f") -> {model_dir}")
    model_dir.mkdir(parents=True, exist_ok=True)
    (model_dir / STAMP).unlink(missing_ok=True)
    result = train(train_config(domain=domain, train_file=data, out_dir=model_dir, base_model="embedded",
                                labels="raw", max_steps=max_steps, max_minutes=max_minutes, seed=0,
                                progress=progress))
    t2 = time.perf_counter()
    steps = getattr(result, "steps", None) or getattr(result, "global_step", None)
    (model_dir / STAMP).write_text(json.dumps({
        "domain": domain, "rows": len(rows), "max_minutes": max_minutes, "max_steps": max_steps,
        "steps": steps, "best_step": result.manifest.training.get("best_step"), "train_seconds": round(t2 - t1, 1), "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }, indent=2))
    return ModelReport(model_dir, True, len(rows), t1 - t0, t2 - t1, steps)
