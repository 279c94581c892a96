"""translator_node: English commands (``command``) → LTL formulas (``ltl``).

Subscribes ``command`` (std_msgs/String: plain text or JSON ``{"id", "command"[, "start"]}``,
``msg_schemas/command.schema.json``; reliable, volatile), publishes ``ltl``
(std_msgs/String, JSON per ``msg_schemas/translation.schema.json``, latched).
Bad input (empty, too long, not UTF-8, lone surrogates, malformed or deep JSON,
missing fields) is answered at once with status ``error``; accepted commands
wait in a bounded queue for the model (:class:`~.worker_node.QueuedWorkerNode`).
Ids: a resent (id, command) is answered once, then replayed from memory
(:mod:`.replay`); the same id with another command is answered with an error.
Parameters: ``config/translator.yaml``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from std_msgs.msg import String

from . import messages as m
from ..config_meta import meta
from .params import ConfigError, declare_config, watch_config
from .qos import COMMAND_DEPTH, latched_qos
from .replay import CONFLICT, NEW, PENDING, REPLAY
from .spin import StartError, run_node
from .worker_node import QueuedWorkerNode


@dataclass
class TranslatorNodeConfig:
    """The node's own settings; the model's are the translator's ``TranslatorConfig``."""

    model_dir: str = field(default="", metadata=meta(
        "Folder of the trained translation model; empty = the embedded model that `nl2ltl-ros demo` "
        "trains into the user cache dir", read_only=True))
    domain: str = field(default="drone", metadata=meta("Task domain (config/domains/<domain>.yaml)",
                                                       read_only=True))
    max_command_chars: int = field(default=2000, metadata=meta(
        "Longer commands are answered with an error", 1, 1_000_000))
    queue_size: int = field(default=COMMAND_DEPTH, metadata=meta(
        "Commands waiting for the model; beyond it new ones get an error", 1, 100_000))
    max_batch: int = field(default=16, metadata=meta(
        "Queued commands translated together in one batch through the model (a burst from many robots: "
        "the same answers, 1.4x the commands per second measured on 2 cores); a lone command is never held back to "
        "wait for others; 1 = one at a time", 1, 1024))

    def __post_init__(self) -> None:
        if self.max_command_chars < 1 or self.queue_size < 1 or self.max_batch < 1:
            raise ValueError("max_command_chars, queue_size and max_batch must be >= 1")


def load_translator(node: "TranslatorNode") -> Any:
    """The model named by the parameters (ConfigError for bad settings, StartError if it won't load)."""
    from ..resources import default_model_dir
    from ..translation import Translator, TranslatorConfig

    node.translator_config = declare_config(node, TranslatorConfig)
    model_dir = node.settings.model_dir or str(default_model_dir(node.settings.domain))
    try:
        return Translator.load(model_dir, node.translator_config, node.settings.domain)  # domain: lifted models
    except Exception as e:  # noqa: BLE001 - ModelLoadError and whatever loading raises
        hint = ""
        if not node.settings.model_dir and not Path(model_dir).exists():
            hint = (" (no model_dir given and the default embedded model is not trained yet: "
                    "run `nl2ltl-ros demo` once, or set model_dir)")
        raise StartError(f"cannot load the translation model from {model_dir}: {e}{hint}") from e


def _domain_name(domain: str) -> Optional[str]:
    """The name inside a domain YAML path (``domain:=/path/office.yaml``), else None."""
    if not domain.endswith((".yaml", ".yml")):
        return None
    from ..domain import load_domain

    return load_domain(domain).name


class TranslatorNode(QueuedWorkerNode):
    """``TranslatorNode(translator=None, *, namespace=None, context=None, parameter_overrides=None,
    cli_args=None)``; without ``translator`` the model is loaded from ``model_dir``."""

    def __init__(self, translator: Any = None, *, node_name: str = "translator_node",
                 namespace: Optional[str] = None, context=None, parameter_overrides=None,
                 cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides)
        self.settings = declare_config(self, TranslatorNodeConfig)
        watch_config(self, TranslatorNodeConfig, lambda: self.settings, lambda c: setattr(self, "settings", c))
        if translator is None:
            translator = load_translator(self)
        else:
            self.translator_config = getattr(translator, "config", None)
        dom = getattr(getattr(translator, "domain", None), "name", None)
        if dom is not None and dom not in (self.settings.domain, _domain_name(self.settings.domain)):
            raise ConfigError(f"domain={self.settings.domain!r} but the model was trained for {dom!r}")
        self.translator = translator
        self.model_name = str(getattr(translator, "name", "") or type(translator).__name__)
        self._pub = self.create_publisher(String, "ltl", latched_qos())
        self.add_text_input("command")
        self.get_logger().info(f"translating commands with {self.model_name} "
                               f"(domain {self.settings.domain}); listening on 'command'")

    # --- io group ---------------------------------------------------------------------------------
    def on_text(self, text: str) -> None:
        cmd = m.parse_command(text, max_chars=self.settings.max_command_chars)
        verdict, stored = self.replay.claim(cmd.id, cmd.replay_key)
        if verdict == REPLAY:
            self.counts["replayed"] += 1
            self._publish(stored)
        elif verdict == PENDING:
            self.counts["resent"] += 1  # its answer is on the way
        elif verdict == CONFLICT:
            self.reject(cmd.id, cmd.text, "id reused with a different command")
        elif verdict == NEW and not self.enqueue(cmd):
            self.replay.finish(cmd.id, cmd.replay_key, None)
            self.reject(cmd.id, cmd.text, f"translator busy: {self.settings.queue_size} commands queued")

    def reject(self, ident: str, text: str, reason: str) -> None:
        self.counts["rejected"] += 1
        self.log_warning(f"command {ident} rejected: {reason}")
        self._publish(m.translation_error_payload(ident, text, reason, self.model_name))

    # --- work group -------------------------------------------------------------------------------
    def batch_limit(self) -> int:
        return self.settings.max_batch if hasattr(self.translator, "translate_batch") else 1

    def work(self, cmd: m.Command) -> None:
        t0 = time.perf_counter()
        self._answer(cmd, self.translator.translate(cmd.text), t0)

    def work_many(self, cmds: list) -> None:
        """Commands that queued up during a translation, in one ``translate_batch`` call: each gets
        the result of its own text (results come back in order); if the batch call fails, each is
        translated alone, so one bad command cannot take the others' answers with it."""
        t0 = time.perf_counter()
        try:
            results = self.translator.translate_batch([cmd.text for cmd in cmds])
            if len(results) != len(cmds):
                raise RuntimeError(f"{len(results)} results for {len(cmds)} commands")
        except Exception as e:  # noqa: BLE001 - fall back to one at a time
            self.log_warning(f"batch of {len(cmds)} failed ({e!r}); translating each alone")
            super().work_many(cmds)
            return
        self.counts["batches"] += 1
        for cmd, result in zip(cmds, results):
            self.work_one(cmd, lambda cmd=cmd, result=result: self._answer(cmd, result, t0))

    def _answer(self, cmd: m.Command, result: Any, t0: float) -> None:
        payload = m.translation_payload(cmd.id, cmd.text, result)
        if not payload["latency_ms"]:
            payload["latency_ms"] = (time.perf_counter() - t0) * 1e3
        if cmd.start is not None:  # carried to the planner, which checks it
            payload["start"] = list(cmd.start)
        m.validate(payload, "translation")
        self.counts[payload["status"]] += 1
        self._publish(payload)
        # errors are not remembered: a resend tries again
        self.replay.finish(cmd.id, cmd.replay_key, payload if payload["status"] != "error" else None)

    def work_failed(self, cmd: m.Command, exc: BaseException) -> None:
        self.replay.finish(cmd.id, cmd.replay_key, None)
        self.counts["error"] += 1
        self._publish(m.translation_error_payload(cmd.id, cmd.text, f"translation failed: {exc}", self.model_name))

    def _publish(self, payload: dict) -> None:
        try:
            data = m.dump(payload, "translation")
        except m.PayloadError as e:  # our bug, not the sender's: still answer, with a valid payload
            self.log_error(f"invalid outgoing translation payload: {e.reason}")
            payload = m.translation_error_payload(e.id, str(payload.get("command", "")),
                                                  f"internal error: {e.reason}", self.model_name)
            data = m.dump(payload, "translation")
        self.publish_text(self._pub, data)
        self.counts["answered"] += 1


def main(args=None) -> int:
    return run_node(TranslatorNode, "translator_node", args, exit_at_once=True)


if __name__ == "__main__":
    sys.exit(main())
