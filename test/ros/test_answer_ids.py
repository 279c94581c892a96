"""Every answer carries the request's own id, also when the node fails on the request (issue 25)."""

from __future__ import annotations

import pytest

from nl2ltl_ros.ros.worker_node import _request_id

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("text, ident", [
    ('{"id": "mine-1", "command": "x"}', "mine-1"),
    ('\ufeff {"command": "x", "id": "mine-2", "start": [1e999]}', "mine-2"),
    ('{"id": "mine-3", "command": "unterminated', "mine-3"),  # not JSON whole: the key alone
])
def test_an_internal_error_is_answered_under_the_requests_id(text, ident):
    assert _request_id(text) == ident


@pytest.mark.parametrize("text", ["plain text", "", '{"id": 5}', '{"nested": {"id": "inner"}}'])
def test_without_a_readable_id_a_fresh_one(text):
    assert _request_id(text).startswith("cmd-")
