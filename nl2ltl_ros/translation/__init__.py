"""Natural language → LTL translation (paper §IV-B): fine-tuning, constrained
decoding, confidence, evaluation.  The only package that imports torch and
transformers, and only inside functions, so importing it stays cheap."""

from .config import EMBEDDED, DecodingMode, LabelType, TrainConfig, TranslatorConfig
from .results import ModelLoadError
from .results import Candidate, TranslationResult, TranslationStatus
from .training import TrainResult, TrainStatus, train
from .translator import Translator
from .evaluation import evaluate_model

__all__ = [
    "Candidate", "DecodingMode", "EMBEDDED", "LabelType", "ModelLoadError", "TrainConfig", "TrainResult",
    "TrainStatus", "TranslationResult", "TranslationStatus", "Translator", "TranslatorConfig",
    "evaluate_model", "train",
]
