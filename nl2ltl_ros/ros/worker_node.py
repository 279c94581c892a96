"""The base of the request/answer nodes: every input answered, slow work off the subscription thread.

A :class:`QueuedWorkerNode` has two callback groups.  The ``io`` group runs the
subscriptions: it decodes a message, answers bad input at once and queues the
rest (bounded: a full queue is answered with an error).  The ``work`` group
drains the queue (model inference, the MILP).  No exception from a message
reaches the executor: each is logged (escaped, so a sender cannot forge log
lines) and answered.  A subclass implements:

* ``on_text(text)`` (io group): parse one String input; raise ``messages.PayloadError``
  for bad input (answered by ``reject``), answer at once, or ``self.enqueue(item)``;
* ``work(item)`` (work group): the slow part; it answers, and so must
  ``work_failed(item, exc)`` when ``work`` raises; a subclass that can do several
  items at once sets ``batch_limit()`` and ``work_many(items)`` (a burst is then
  drained that many at a time; each item must still get its own answer);
* ``reject(ident, text, reason)``: publish an error answer.

More inputs (e.g. ``odom``): ``self.add_input(msg_type, topic, callback, qos)``
runs ``callback(msg)`` in the io group with the same protection; a String topic
that must hear latched and volatile publishers alike: ``self.add_text_input(topic)``.
Answers are remembered by (id, text) in ``self.replay`` (:mod:`.replay`).
"""

from __future__ import annotations

import collections
import threading
from typing import Any, Callable, Optional

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from std_msgs.msg import String

from . import messages as m
from .qos import command_qos, latched_qos
from .replay import ReplayMemory, SampleDedupe


def _request_id(text: str) -> str:
    """The id of the request ``text`` where it can be read (a JSON object's top-level ``"id"``),
    else a fresh one: an answer to a request this node failed on still goes out under its id."""
    try:
        ident = m.load_json(m.strip_bom(text), "request").get("id") if m.strip_bom(text).startswith("{") else None
    except Exception:  # noqa: BLE001 - unreadable whole: look for the key alone
        ident = None
    if not m.readable_id(ident):
        try:
            ident = m.id_from_text(text)
        except Exception:  # noqa: BLE001
            ident = None
    return ident if m.readable_id(ident) else m.new_id()


class QueuedWorkerNode(Node):
    def __init__(self, node_name: str, *, namespace: Optional[str] = None, context=None,
                 parameter_overrides=None, cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides or [])
        self.io_group = MutuallyExclusiveCallbackGroup()
        self.work_group = MutuallyExclusiveCallbackGroup()
        self.counts: collections.Counter = collections.Counter()
        self.replay = ReplayMemory()
        self._queue: collections.deque = collections.deque()
        self._lock, self._pub_lock = threading.Lock(), threading.Lock()
        self._wake = self.create_guard_condition(self._drain, callback_group=self.work_group)

    # --- subclass interface -----------------------------------------------------------------------
    def on_text(self, text: str) -> None:
        raise NotImplementedError

    def work(self, item: Any) -> None:
        raise NotImplementedError

    def work_failed(self, item: Any, exc: BaseException) -> None:
        raise NotImplementedError

    def reject(self, ident: str, text: str, reason: str) -> None:
        raise NotImplementedError

    def queue_limit(self) -> int:
        return self.settings.queue_size  # type: ignore[attr-defined]

    # --- inputs ---------------------------------------------------------------------------------
    def add_input(self, msg_type, topic: str, callback: Callable, qos, *, raw: bool = False,
                  with_info: bool = False, **kw):
        """Subscribe ``callback(msg)`` (``callback(msg, info)`` with ``with_info``: rclpy's
        MessageInfo dict) in the io group; an exception it raises is logged, never fatal."""
        def run(*args) -> None:
            try:
                callback(*args)
            except Exception as e:  # noqa: BLE001 - never let one message stop the executor
                self.counts["internal_errors"] += 1
                self.log_error(f"unexpected error handling a message on {topic!r}: {e!r}")

        guarded = (lambda msg, info: run(msg, info)) if with_info else (lambda msg: run(msg))
        return self.create_subscription(msg_type, topic, guarded, qos, callback_group=self.io_group,
                                        raw=raw, **kw)

    def add_text_input(self, topic: str, *, latched_too: bool = False) -> None:
        """std_msgs/String input read raw (non-UTF-8 gets an error answer, not a crash).

        ``latched_too``: a volatile and a transient-local subscription, so both
        default-QoS publishers (``ros2 topic pub``) and latched ones (their last
        sample too) are heard; a sample reaching both is handled once.
        """
        dedupe = SampleDedupe()

        def on_raw(raw: bytes, info) -> None:
            if latched_too and not dedupe.first(info):
                return
            self.counts["received"] += 1
            text = ""
            try:
                try:
                    text = m.decode_string_cdr(raw)
                    self.on_text(text)
                except m.PayloadError as e:
                    self.reject(e.id, e.text, e.reason)
            except Exception as e:  # noqa: BLE001 - RecursionError, a bug: still answer, under its id
                self.counts["internal_errors"] += 1
                self.log_error(f"unexpected error handling a message on {topic!r}: {e!r}")
                self.reject(_request_id(text), "", f"internal error: {type(e).__name__}: {m.safe_log(e, 200)}")

        self.add_input(String, topic, on_raw, command_qos(), raw=True, with_info=True)
        if latched_too:
            quiet = SubscriptionEventCallbacks(incompatible_qos=lambda _e: None)  # volatile publishers
            self.add_input(String, topic, on_raw, latched_qos(command_qos().depth), raw=True, with_info=True,
                           event_callbacks=quiet)

    # --- the queue --------------------------------------------------------------------------------
    def enqueue(self, item: Any) -> bool:
        """Queue ``item`` for ``work``; False (nothing queued) when the queue is full."""
        with self._lock:
            if len(self._queue) >= self.queue_limit():
                return False
            self._queue.append(item)
        self._wake.trigger()
        return True

    def pending(self) -> int:
        with self._lock:
            return len(self._queue)

    def batch_limit(self) -> int:
        """Most queued items one ``work_many`` call takes (1: one ``work`` call per item)."""
        return 1

    def work_many(self, items: list) -> None:
        """Several queued items at once (a subclass may batch them); by default each alone."""
        for item in items:
            self.work_one(item)

    def work_one(self, item: Any, run: Optional[Callable[[], None]] = None) -> None:
        """``work(item)`` (or ``run()``, which answers ``item``); if it raises, ``work_failed``
        answers (and if that raises, it is logged)."""
        try:
            run() if run is not None else self.work(item)
        except Exception as e:  # noqa: BLE001 - one bad request must not stop the node
            self.counts["work_failed"] += 1
            self.log_error(f"work failed: {e!r}")
            try:
                self.work_failed(item, e)
            except Exception as e2:  # noqa: BLE001
                self.log_error(f"could not answer a failed request: {e2!r}")

    def _drain(self) -> None:
        while True:
            with self._lock:
                if not self._queue:
                    return
                items = [self._queue.popleft() for _ in range(min(len(self._queue), max(1, self.batch_limit())))]
            if len(items) == 1:
                self.work_one(items[0])
                continue
            try:
                self.work_many(items)
            except Exception as e:  # noqa: BLE001 - work_many answers its items; this is a bug in it
                self.counts["internal_errors"] += 1
                self.log_error(f"batch work failed: {e!r}")

    # --- output -----------------------------------------------------------------------------------
    def publish(self, pub, msg) -> None:
        with self._pub_lock:
            pub.publish(msg)

    def publish_text(self, pub, data: str) -> None:
        self.publish(pub, String(data=m.clean(data)))

    def log_warning(self, text: str) -> None:
        self.get_logger().warning(m.safe_log(text, 2000))

    def log_error(self, text: str) -> None:
        self.get_logger().error(m.safe_log(text, 2000))
