"""translator_node: English commands (``command``) → LTL formulas (``ltl``).

Subscribes ``command`` (std_msgs/String: plain text or JSON ``{"id", "command"}``,
``msg_schemas/command.schema.json``), publishes ``ltl`` (std_msgs/String, JSON
per ``msg_schemas/translation.schema.json``, latched).  Bad input (empty, too
long, not UTF-8, malformed JSON, missing fields) is answered at once with
status ``error`` by the ``io`` callback group; accepted commands wait in a
bounded queue that the ``work`` group (model inference) drains, so the node
stays responsive under a MultiThreadedExecutor.  Parameters: see
``config/translator.yaml``.
"""

from __future__ import annotations

import collections
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, Optional

import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from std_msgs.msg import String

from . import messages as m
from .params import ConfigError, ParamSpec, declare_config, watch_config
from .qos import COMMAND_DEPTH, command_qos, latched_qos
from .spin import spin_until_shutdown


REMEMBER = 1000  # answers kept by id, so a client resending a command gets the same answer


@dataclass
class TranslatorNodeConfig:
    """The node's own settings; the model's are the translator's ``TranslatorConfig``."""

    model_dir: str = ""  # empty: the demo's embedded model under the user cache dir
    domain: str = "drone"
    max_command_chars: int = 2000
    queue_size: int = COMMAND_DEPTH

    def __post_init__(self) -> None:
        if self.max_command_chars < 1 or self.queue_size < 1:
            raise ValueError("max_command_chars and queue_size must be >= 1")


NODE_SPECS = {
    "model_dir": ParamSpec("Folder of the trained translation model; empty = the embedded model "
                           "that `nl2ltl-ros demo` trains into the user cache dir", read_only=True),
    "domain": ParamSpec("Task domain (config/domains/<domain>.yaml)", read_only=True),
    "max_command_chars": ParamSpec("Longer commands are answered with an error", 1, 1_000_000),
    "queue_size": ParamSpec("Commands waiting for the model; beyond it new ones get an error", 1, 100_000),
}
# the model's settings are fixed once it is loaded (read-only); the node's own ones change live
TRANSLATOR_SPECS = {
    "decoding": ParamSpec("Decoding: trie (only the domain's formulas), grammar (any well-formed "
                          "formula over its APs), none (unconstrained)", choices=("trie", "grammar", "none"),
                          read_only=True),
    "beam_size": ParamSpec("Beam width of the decoder", 1, 64, read_only=True),
    "top_k": ParamSpec("Candidates reported with each answer (for clarification)", 1, 50, read_only=True),
    "confidence_threshold": ParamSpec("Below this confidence the answer is status clarify", 0.0, 1.0, read_only=True),
    "max_input_chars": ParamSpec("Longest input the model reads", 1, 1_000_000, read_only=True),
    "max_source_tokens": ParamSpec("Input tokens kept by the tokenizer", 4, 512, read_only=True),
    "length_penalty": ParamSpec("Beam length penalty (0: plain log-probability)", -10.0, 10.0, read_only=True),
    "num_threads": ParamSpec("torch intra-op threads; 0 = torch's default", 0, 64, none_as=0, read_only=True),
    "lean_decoding": ParamSpec("The embedded model decodes without generate (same answers, faster)", read_only=True),
}


def translator_config_cls() -> type:
    from ..translation import TranslatorConfig

    return TranslatorConfig


def default_model_dir(domain: str) -> str:
    from ..demo.model import default_model_dir as d

    return str(d(domain))


class TranslatorNode(Node):
    """``TranslatorNode(translator=None, *, context=None, parameter_overrides=None, cli_args=None)``.

    Without ``translator`` the model is loaded from ``model_dir`` (raises the
    translator's ``ModelLoadError`` when that fails); tests inject a small one.
    """

    def __init__(self, translator: Any = None, *, node_name: str = "translator_node",
                 namespace: Optional[str] = None, context=None, parameter_overrides=None,
                 cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides or [])
        self.settings = declare_config(self, TranslatorNodeConfig, NODE_SPECS)
        watch_config(self, TranslatorNodeConfig, NODE_SPECS, lambda: self.settings,
                     lambda c: setattr(self, "settings", c))
        if translator is None:
            self.translator_config = declare_config(self, translator_config_cls(), TRANSLATOR_SPECS)
            from ..translation import Translator

            model_dir = self.settings.model_dir or default_model_dir(self.settings.domain)
            translator = Translator.load(model_dir, self.translator_config)
        else:
            self.translator_config = getattr(translator, "config", None)
        dom = getattr(getattr(translator, "domain", None), "name", None)
        if dom is not None and dom != self.settings.domain:
            raise ConfigError(f"parameter domain={self.settings.domain!r} but the model was trained for {dom!r}")
        self.translator = translator
        self.model_name = str(getattr(translator, "name", "") or type(translator).__name__)
        self._queue: collections.deque = collections.deque()
        self._queued: set = set()
        self._answered: collections.OrderedDict = collections.OrderedDict()  # last REMEMBER answers by id
        self._lock = threading.Lock()
        self._pub_lock = threading.Lock()
        self.counts = collections.Counter()
        io, self._work_group = MutuallyExclusiveCallbackGroup(), MutuallyExclusiveCallbackGroup()
        self._pub = self.create_publisher(String, "ltl", latched_qos())
        self._sub = self.create_subscription(String, "command", self._on_command, command_qos(),
                                             callback_group=io, raw=True)
        self._wake = self.create_guard_condition(self._drain, callback_group=self._work_group)
        self.get_logger().info(f"translating commands with {self.model_name} "
                               f"(domain {self.settings.domain}); listening on 'command'")

    # --- io group: decode, validate, enqueue --------------------------------------------------
    def _on_command(self, raw: bytes) -> None:
        self.counts["received"] += 1
        try:
            self._accept(raw)
        except Exception as e:  # noqa: BLE001 - never let one message stop the executor
            self.counts["internal_errors"] += 1
            self.get_logger().error(f"unexpected error handling a command: {e!r}")

    def _accept(self, raw: bytes) -> None:
        try:
            cmd = m.parse_command(m.decode_string_cdr(raw), max_chars=self.settings.max_command_chars)
        except m.PayloadError as e:
            self._reject(e.id, e.text, e.reason)
            return
        with self._lock:  # ids are idempotent: a resent command is answered once, then from memory
            cached = self._answered.get(cmd.id)
            duplicate = cached is None and cmd.id in self._queued
            full = len(self._queue) >= self.settings.queue_size
            if cached is None and not duplicate and not full:
                self._queue.append(cmd)
                self._queued.add(cmd.id)
        if cached is not None:
            self.counts["resent"] += 1
            self._publish(cached, remember=False)
            return
        if duplicate:
            self.counts["resent"] += 1
            return
        if full:
            self._reject(cmd.id, cmd.text, f"translator busy: {self.settings.queue_size} commands queued")
            return
        self._wake.trigger()

    def _reject(self, ident: str, text: str, reason: str) -> None:
        self.counts["rejected"] += 1
        self.get_logger().warning(f"command {ident} rejected: {reason}")
        self._publish(m.translation_error_payload(ident, text, reason, self.model_name))

    # --- work group: inference --------------------------------------------------------------
    def _drain(self) -> None:
        while True:
            with self._lock:
                if not self._queue:
                    return
                cmd = self._queue.popleft()
                self._queued.discard(cmd.id)
            t0 = time.perf_counter()
            try:
                payload = m.translation_payload(cmd.id, cmd.text, self.translator.translate(cmd.text))
                if not payload["latency_ms"]:
                    payload["latency_ms"] = (time.perf_counter() - t0) * 1e3
                m.validate(payload, "translation")
            except Exception as e:  # noqa: BLE001 - one bad command must not stop the node
                self.get_logger().error(f"command {cmd.id}: translation failed: {e!r}")
                payload = m.translation_error_payload(cmd.id, cmd.text, f"translation failed: {e}",
                                                      self.model_name)
            self.counts[payload["status"]] += 1
            self._publish(payload)

    def _publish(self, payload: dict, remember: bool = True) -> None:
        try:
            data = m.dump(payload, "translation")
        except m.PayloadError as e:  # our bug, not the sender's: still answer, with a valid payload
            self.get_logger().error(f"invalid outgoing translation payload: {e.reason}")
            payload = m.translation_error_payload(e.id, str(payload.get("command", "")),
                                                  f"internal error: {e.reason}", self.model_name)
            data, remember = m.dump(payload, "translation"), False
        with self._pub_lock:
            self._pub.publish(String(data=data))
        if remember and payload["status"] != "error":
            with self._lock:
                self._answered[payload["id"]] = payload
                while len(self._answered) > REMEMBER:
                    self._answered.popitem(last=False)
        self.counts["answered"] += 1

    def pending(self) -> int:
        with self._lock:
            return len(self._queue)


def _fail(msg: str) -> int:
    rclpy.logging.get_logger("translator_node").fatal(msg)
    print(f"translator_node: {msg}", file=sys.stderr)
    return 1


def main(args=None) -> int:
    rclpy.init(args=args)
    try:
        try:
            node = TranslatorNode()
        except ConfigError as e:
            return _fail(f"invalid parameters: {e}")
        except Exception as e:  # noqa: BLE001 - ModelLoadError and whatever loading raises
            if not rclpy.ok():  # stopped (Ctrl-C) while loading: not a model problem
                return 0
            return _fail(f"cannot load the translation model: {e} (set the model_dir parameter, or run "
                         "`nl2ltl-ros demo` once to train the default embedded model)")
        return spin_until_shutdown(node)
    finally:
        if rclpy.ok():
            rclpy.shutdown()


if __name__ == "__main__":
    sys.exit(main())
