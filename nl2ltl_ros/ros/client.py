"""A client for the two nodes: publish commands, collect the answers by id.

``CommandClient`` is a plain Node; some executor must spin it (``Session`` in
:mod:`.bringup` does, so does ``nl2ltl-ros send``).  Answers are matched by
``id``: the ``ltl`` message, then the ``plan_status`` message, whose
``path_stamp`` names the ``plan`` Path published just before it.
"""

from __future__ import annotations

import collections
import json
import threading
import time
from dataclasses import dataclass
from typing import Optional, Union

from nav_msgs.msg import Path
from rclpy.node import Node
from std_msgs.msg import String

from . import messages as m
from .convert import from_time
from .qos import command_qos, result_reader_qos

PLAN_DONE = ("optimal", "feasible", "infeasible", "timeout", "error")
PATH_GRACE_S = 2.0  # how long a status waits for its Path


@dataclass
class Answer:
    id: str
    translation: Optional[dict] = None
    status: Optional[dict] = None
    path: Optional[Path] = None
    sent_at: float = 0.0
    translated_at: float = 0.0
    planned_at: float = 0.0
    status_count: int = 0  # plan_status messages seen for this id (a restarted planner re-plans)

    @property
    def needs_plan(self) -> bool:
        return self.translation is not None and self.translation.get("status") == "ok"

    def done(self, plan: bool = True) -> bool:
        """The formula arrived (and, with ``plan``, the planner's status: it answers every id)."""
        if self.translation is None:
            return False
        return not plan or self.status is not None


class CommandClient(Node):
    def __init__(self, *, node_name: str = "nl2ltl_client", context=None, keep_paths: int = 256,
                 namespace: Optional[str] = None) -> None:
        super().__init__(node_name, context=context, namespace=namespace)
        self._cv = threading.Condition()
        self.answers: dict[str, Answer] = {}
        self.unmatched: list[dict] = []
        self._paths: collections.OrderedDict = collections.OrderedDict()
        self._sent: dict[str, str] = {}
        self._keep_paths = keep_paths
        self._pub = self.create_publisher(String, "command", command_qos())
        self.create_subscription(String, "ltl", self._on_ltl, result_reader_qos())
        self.create_subscription(String, "plan_status", self._on_status, result_reader_qos())
        self.create_subscription(Path, "plan", self._on_path, result_reader_qos(depth=64))

    # --- sending --------------------------------------------------------------------------------
    def wait_for_nodes(self, timeout: float = 10.0, planner: bool = True, translator: bool = True) -> bool:
        """Until a translator listens on ``command`` (and a planner publishes ``plan_status``)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            ok = self._pub.get_subscription_count() > 0 or not translator
            if planner:
                ok = ok and self.count_publishers("plan_status") > 0
            if ok:
                return True
            time.sleep(0.05)
        return False

    def send(self, text: str, ident: Optional[str] = None, start=None) -> str:
        """Publish ``text`` under ``ident`` (default: a fresh uuid id, never reused across processes);
        ``start``: the plan's start, [x, y, z] or the 12-number state (the planner checks it)."""
        ident = ident or m.new_id("client")
        payload = {"id": ident, "command": text}
        if start is not None:
            payload["start"] = [float(v) for v in start]
        data = json.dumps(payload)
        with self._cv:
            self.answers[ident] = Answer(ident, sent_at=time.monotonic())
            self._sent[ident] = data
        self._pub.publish(String(data=data))
        return ident

    def send_raw(self, data: Union[str, bytes]) -> None:
        """Publish text as is, or ``bytes`` as the serialized String's payload (non-UTF-8 tests)."""
        if isinstance(data, bytes):
            self._pub.publish(m.encode_string_cdr(data))
        else:
            self._pub.publish(String(data=data))

    # --- receiving -----------------------------------------------------------------------------
    def _entry(self, payload: dict) -> Optional[Answer]:
        ident = payload.get("id")
        if not isinstance(ident, str):
            return None
        a = self.answers.get(ident)
        if a is None:
            a = self.answers[ident] = Answer(ident)
        return a

    def _on_ltl(self, msg: String) -> None:
        try:
            payload = json.loads(msg.data)
        except json.JSONDecodeError:
            return
        with self._cv:
            a = self._entry(payload)
            if a is None:
                self.unmatched.append(payload)
            elif a.translation is None:
                a.translation, a.translated_at = payload, time.monotonic()
            self._cv.notify_all()

    def _on_status(self, msg: String) -> None:
        try:
            payload = json.loads(msg.data)
        except json.JSONDecodeError:
            return
        with self._cv:
            a = self._entry(payload)
            if a is None:
                self.unmatched.append(payload)
                return
            a.status, a.planned_at = payload, time.monotonic()
            a.status_count += 1
            stamp = payload.get("path_stamp")
            if stamp is not None:
                a.path = self._find_path(stamp)
            self._cv.notify_all()

    def _on_path(self, msg: Path) -> None:
        with self._cv:
            self._paths[round(from_time(msg.header.stamp), 6)] = msg
            while len(self._paths) > self._keep_paths:
                self._paths.popitem(last=False)
            for a in self.answers.values():  # a status that overtook its Path
                st = a.status
                if st and st.get("path_stamp") is not None and a.path is None:
                    a.path = self._find_path(st["path_stamp"])
            self._cv.notify_all()

    def _find_path(self, stamp: float) -> Optional[Path]:
        return self._paths.get(round(float(stamp), 6))

    def wait(self, ident: str, timeout: float = 30.0, *, plan: bool = True,
             resend_every: Optional[float] = None) -> Answer:
        """The answer for ``ident`` once complete (or as far as it got by ``timeout``).

        ``resend_every``: publish the command again while no formula has come back
        (e.g. the translator restarted and missed it); the translator answers an id once.
        """
        end = time.monotonic() + timeout
        next_send = time.monotonic() + (resend_every or timeout + 1)

        def ready() -> bool:
            a = self.answers.get(ident)
            if a is None or not a.done(plan):
                return False
            st = a.status
            waiting_path = plan and st and st.get("path_stamp") is not None and a.path is None
            # a Path overwritten in the reader's queue before it was taken is not waited for forever
            return not waiting_path or time.monotonic() - a.planned_at > PATH_GRACE_S

        with self._cv:
            while not ready():
                now = time.monotonic()
                left = end - now
                if left <= 0:
                    break
                a = self.answers.get(ident)
                if resend_every and now >= next_send and ident in self._sent and (a is None or a.translation is None):
                    self._pub.publish(String(data=self._sent[ident]))
                    next_send = now + resend_every
                self._cv.wait(min(left, 0.1))
            return self.answers.setdefault(ident, Answer(ident))

    def wait_all(self, idents, timeout: float, *, plan: bool = True) -> dict[str, Answer]:
        end = time.monotonic() + timeout
        return {i: self.wait(i, max(end - time.monotonic(), 0.0), plan=plan) for i in idents}
