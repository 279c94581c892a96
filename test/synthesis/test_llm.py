"""The LLM paraphraser against a chat-completions server on 127.0.0.1 that the tests run."""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import parse_infix
from nl2ltl_ros.synthesis import LLMConfig, SynthesisConfig, synthesize
from nl2ltl_ros.synthesis.paraphrase.llm import LLMError, LLMParaphraser, LLMReplyError, parse_numbered_list

GOOD = "\n".join(f"{i}. Paraphrase number {i} of the command." for i in range(1, 11))


class FakeEndpoint:
    """Scripted replies: each entry is (status, body) or ("sleep", seconds, body)."""

    def __init__(self):
        self.script: list = []
        self.requests: list[dict] = []
        self.default = (200, GOOD)
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a):  # keep test output clean
                pass

            def do_POST(self):
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.requests.append({"path": self.path, "body": body, "auth": self.headers.get("Authorization")})
                step = outer.script.pop(0) if outer.script else outer.default
                if step[0] == "sleep":
                    time.sleep(step[1])
                    step = (200, step[2])
                status, content = step
                if status == 200 and not content.startswith("RAW:"):
                    payload = json.dumps({"choices": [{"message": {"role": "assistant", "content": content}}]})
                else:
                    payload = content[4:] if content.startswith("RAW:") else json.dumps({"error": "slow down"})
                data = payload.encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                if status == 429:
                    self.send_header("Retry-After", "0")
                self.end_headers()
                self.wfile.write(data)

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def close(self):
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def endpoint():
    ep = FakeEndpoint()
    yield ep
    ep.close()


def _client(endpoint, tmp_path, **kw) -> tuple[LLMParaphraser, list]:
    sleeps: list = []
    cfg = LLMConfig(base_url=endpoint.url, model="fake-model", api_key="k", cache_dir=tmp_path / "cache",
                    backoff_s=0.01, **kw)
    return LLMParaphraser(cfg, sleep=sleeps.append), sleeps


F = parse_infix("F blue_room")


def test_numbered_list_parsing():
    assert parse_numbered_list("Sure!\n1. Go to the blue room.\n2) Head to the blue room\n\n3: \"Visit it\"\nthanks") == [
        "Go to the blue room.", "Head to the blue room", "Visit it"]
    assert parse_numbered_list("no list here") == []


def test_happy_path_sends_the_paper_prompt_and_caches(endpoint, tmp_path):
    para, _ = _client(endpoint, tmp_path)
    out = para.paraphrase("go to the blue room", F, 10)
    assert [p.text for p in out] == [f"Paraphrase number {i} of the command." for i in range(1, 11)]
    assert all(p.formula == F for p in out)
    req = endpoint.requests[0]
    assert req["path"] == "/v1/chat/completions" and req["auth"] == "Bearer k"
    assert req["body"]["model"] == "fake-model"
    prompt = req["body"]["messages"][0]["content"]
    assert prompt.startswith("Rephrase the source sentence in 10 different ways. Make the outputs as diverse as possible.")
    assert "Source: go to the blue room" in prompt
    # a second client (a resumed run) is served from the cache: no new request
    again, _ = _client(endpoint, tmp_path)
    assert [p.text for p in again.paraphrase("go to the blue room", F, 3)] == [p.text for p in out[:3]]
    assert len(endpoint.requests) == 1 and again.cache_hits == 1


def test_malformed_reply_is_an_error_and_not_cached(endpoint, tmp_path):
    endpoint.script = [(200, "I cannot help with that."), (200, "RAW:{not json"), (200, 'RAW:{"choices": []}')]
    para, _ = _client(endpoint, tmp_path)
    for _ in range(3):
        with pytest.raises(LLMReplyError):
            para.paraphrase("go to the blue room", F, 10)
    assert len(para.cache) == 0
    assert len(para.paraphrase("go to the blue room", F, 10)) == 10  # the next (good) reply works


def test_timeout_is_retried_then_reported(endpoint, tmp_path):
    # the held reply comes after the 2 s timeout whatever the load; the retry's, well within it
    endpoint.script = [("sleep", 4.0, GOOD), (200, GOOD)]
    para, sleeps = _client(endpoint, tmp_path, timeout_s=2.0, max_retries=2)
    assert len(para.paraphrase("go to the blue room", F, 10)) == 10
    assert para.requests == 2 and sleeps == [0.01]

    endpoint.script = [("sleep", 1.0, GOOD)] * 3
    para, sleeps = _client(endpoint, tmp_path, timeout_s=0.2, max_retries=2)
    with pytest.raises(LLMError, match="gave up after 3 attempts"):
        para.paraphrase("go to the red room", F, 10)
    assert sleeps == [0.01, 0.02]  # exponential backoff


def test_http_429_then_success_honours_retry_after(endpoint, tmp_path):
    endpoint.script = [(429, ""), (429, ""), (200, GOOD)]
    para, sleeps = _client(endpoint, tmp_path, max_retries=3)
    assert len(para.paraphrase("go to the blue room", F, 10)) == 10
    assert para.requests == 3 and sleeps == [0.0, 0.0]


def test_non_retryable_status_fails_at_once(endpoint, tmp_path):
    endpoint.script = [(401, "")]
    para, sleeps = _client(endpoint, tmp_path)
    with pytest.raises(LLMError, match="HTTP 401"):
        para.paraphrase("go to the blue room", F, 10)
    assert sleeps == []


def test_pipeline_with_llm_counts_failures_and_gates_rows(endpoint, tmp_path):
    dom = load_domain("pick")
    endpoint.script = [(200, "nonsense")]  # the first sentence fails, the rest succeed
    cfg = SynthesisConfig(paraphraser="llm", per_sentence=10,
                          llm=LLMConfig(base_url=endpoint.url, model="m", cache_dir=tmp_path / "c", backoff_s=0.0))
    rows, report = synthesize(dom, cfg, progress=False)
    assert report.paraphrase_failures == 1
    # the fake endpoint answers every prompt with the same list: across formulas the labels differ,
    # so the rows are distinct; within a formula (two templates) the repeat is an exact duplicate
    assert report.rejected.get("duplicate", 0) > 0
    assert {r["source"] for r in rows} == {"backtranslation", "paraphrase:llm"}
    assert report.formulas_covered == 5


def test_missing_endpoint_settings_are_clear_errors(monkeypatch):
    for var in ("NL2LTL_LLM_BASE_URL", "OPENAI_BASE_URL", "NL2LTL_LLM_MODEL", "OPENAI_MODEL"):
        monkeypatch.delenv(var, raising=False)
    with pytest.raises(ValueError, match="base URL"):
        LLMConfig().resolved()
    monkeypatch.setenv("NL2LTL_LLM_BASE_URL", "http://127.0.0.1:9/v1")
    with pytest.raises(ValueError, match="model"):
        LLMConfig().resolved()
    monkeypatch.setenv("OPENAI_MODEL", "m")
    assert LLMConfig().resolved().model == "m"
