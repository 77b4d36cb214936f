"""Schemathesis against the app's own OpenAPI spec, with alpha's API key.

The schemathesis engine (what ``schemathesis run`` drives) runs its four
phases on the ASGI app in-process: examples, coverage (every boundary and
negative case the schema defines), fuzzing (random valid and invalid cases)
and stateful (sequences following the links schemathesis infers between
operations, e.g. POST a study, then GET its id). Every answer is checked by the
built-in checks (no 5xx, status code / content type / headers / body conform
to the spec, invalid data refused, a request without the key refused, a
resource just created is there) and by :func:`problem_json_for_errors`: every
4xx/5xx answer is ``application/problem+json`` with the RFC 9457 members.

Not checked: ``positive_data_acceptance`` (a schema-valid body may still be a
422: an unknown vessel name, a canal narrower than the ship; the API's
semantic checks are tested in tests/service). The broker is a fake (no
worker); the catalogue is the fixed test list and the squat solver checks are
off (``tests.service._api_support``). Bounded by ``MAX_EXAMPLES`` fuzzed cases
per operation (a time budget would make the engine repeat the fuzzing and
stateful phases until it is spent) and pytest's timeout.
"""
from __future__ import annotations

import os
import time

import pytest
import schemathesis
from schemathesis.config import SchemathesisConfig
from schemathesis.engine import Status, events

from app.problems import MEDIA_TYPE

pytestmark = pytest.mark.slow

MAX_EXAMPLES = int(os.environ.get("FAIRWAY_FUZZ_MAX_EXAMPLES", "60"))  # per operation; raise for a long run
MAX_STEPS = 10
SEED = 20261214


@schemathesis.check
def problem_json_for_errors(ctx, response, case):
    """Every 4xx/5xx answer is problem+json with type, title, status, detail and instance."""
    if response.status_code < 400:
        return None
    ctype = response.headers.get("content-type", [""])
    ctype = ctype[0] if isinstance(ctype, list) else ctype
    assert ctype.startswith(MEDIA_TYPE), f"{response.status_code} answered as {ctype!r}"
    body = response.json()
    missing = {"type", "title", "status", "detail", "instance"} - set(body)
    assert not missing, f"problem body lacks {sorted(missing)}: {body}"
    assert body["status"] == response.status_code, body
    return True


def _describe(event, case_id, node) -> str:
    """One failed check: operation, phase, check, message, and the request and answer that failed it."""
    failure = node.failure_info.failure if node.failure_info else None
    text = f"{event.label} [{event.phase.name}] {node.name}: {getattr(failure, 'title', '')}"
    text += f"\n    {(getattr(failure, 'message', '') or '').strip()[:300]}"
    inter = event.recorder.interactions.get(case_id)
    if inter is not None:
        body = inter.request.body
        text += f"\n    {inter.request.method} {inter.request.uri} {str(body)[:200] if body else ''}"
        if inter.response is not None:
            text += f"\n    -> {inter.response.status_code} {(inter.response.content or b'')[:300]!r}"
    return text


def run_engine(service) -> dict:
    """Run every phase; returns counts per phase, failures and the time taken."""
    config = SchemathesisConfig.from_dict({
        "seed": SEED,
        "headers": {"X-API-Key": service.keys["alpha"]},
        "generation": {"max-examples": MAX_EXAMPLES, "deterministic": True},
        "phases": {"stateful": {"max-steps": MAX_STEPS}},
        "checks": {
            "positive_data_acceptance": {"enabled": False},
            # 413 (body over the limit, e.g. more than 1000 batch items) is a refusal too
            "negative_data_rejection": {"expected-statuses": [400, 401, 403, 404, 405, 406, 409, 413, 415, 422,
                                                               428, 429, "5xx"]},
        },
    })
    schema = schemathesis.openapi.from_asgi("/openapi.json", service.client.app, config=config)
    t0 = time.perf_counter()
    counts: dict[str, dict[str, int]] = {}
    failures: list[str] = []
    errors: list[str] = []
    stop = None
    for event in schemathesis.engine.from_schema(schema).execute():
        if isinstance(event, events.ScenarioFinished):
            phase = counts.setdefault(str(event.phase.name), {"scenarios": 0, "cases": 0})
            phase["scenarios"] += 1
            phase["cases"] += len(event.recorder.cases)
            if event.status == Status.FAILURE:
                for case_id, checks in event.recorder.checks.items():
                    for node in checks:
                        if node.status == Status.FAILURE:
                            failures.append(_describe(event, case_id, node))
        elif isinstance(event, events.NonFatalError):
            errors.append(f"{event.label}: {event.info.message if hasattr(event, 'info') else event}")
        elif isinstance(event, events.FatalError):
            errors.append(f"fatal: {event.exception!r}")
        elif isinstance(event, events.EngineFinished):
            stop = event.stop_reason
            failures.extend(f"after run: {f.title}" for f in event.failures)
    return {"counts": counts, "failures": failures, "errors": errors, "elapsed_s": time.perf_counter() - t0,
            "stop": stop, "operations": len(list(schema.get_all_operations()))}


@pytest.mark.timeout(240)
def test_every_phase_finds_no_failure(module_service):
    out = run_engine(module_service)
    print(f"\nschemathesis: {out['operations']} operations, {out['elapsed_s']:.1f} s, stop={out['stop']}")
    for phase, c in out["counts"].items():
        print(f"  {phase}: {c['scenarios']} scenarios, {c['cases']} cases")
    assert not out["errors"], "\n".join(out["errors"])
    assert not out["failures"], "\n".join(sorted(set(out["failures"])))
    # every operation goes through the examples phase; the request examples are sent
    assert out["counts"]["EXAMPLES"]["scenarios"] == out["operations"], out["counts"]
    assert out["counts"]["EXAMPLES"]["cases"] >= len(request_examples(module_service.client.app)), out["counts"]
    for phase in ("COVERAGE", "FUZZING", "STATEFUL_TESTING"):
        assert out["counts"].get(phase, {}).get("cases", 0) > 0, (phase, out["counts"])


def request_examples(app) -> list[tuple[str, dict]]:
    """(path, body) of every JSON request-body example in the spec (schema ``examples`` and
    content ``example``/``examples``)."""
    spec = app.openapi()
    out = []
    for path, ops in spec["paths"].items():
        for method, op in ops.items():
            content = op.get("requestBody", {}).get("content", {}).get("application/json")
            if method != "post" or not content:
                continue
            schema = content.get("schema", {})
            if "$ref" in schema:
                schema = spec["components"]["schemas"][schema["$ref"].rsplit("/", 1)[1]]
            bodies = list(schema.get("examples", []))
            bodies += [content["example"]] if "example" in content else []
            bodies += [e["value"] for e in content.get("examples", {}).values()]
            out += [(path, b) for b in bodies]
    return out


def test_every_request_example_is_accepted(module_service):
    """The spec's examples are real requests: each POSTed one is accepted (201/202), so the
    examples phase exercises the success paths and a client can copy them."""
    examples = request_examples(module_service.client.app)
    paths = {p for p, _ in examples}
    assert {"/v1/squat-studies", "/v1/batches", "/v1/vessels", "/v1/seakeeping-campaigns"} <= paths, paths
    for path, body in examples:
        r = module_service.client.post(path, json=body, headers=module_service.h())
        assert r.status_code in (201, 202), (path, body, r.text)
