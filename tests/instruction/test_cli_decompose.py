"""`testbench decompose`: one instruction, JSONL batches, bad lines and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from testbench.cli import main


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_one_instruction(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "decompose", "Turn left and walk 2 meters past the sofa.")
    row = json.loads(out)
    assert code == 0
    assert row["error"] is None
    assert row["instruction"] == "Turn left and walk 2 meters past the sofa."
    assert row["graph"] == {
        "stage 1": {
            "waypoint position": "left",
            "distance": 2.0,
            "connected nodes": [{"node": "sofa", "object position": "pass"}],
        }
    }


def test_instruction_without_stage_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "decompose", "Hello, how are you?")
    row = json.loads(out)
    assert code == 2
    assert row["graph"] is None
    assert "no movement or destination found" in row["error"]


def test_jsonl_batch_keeps_going(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    lines = [
        json.dumps({"instruction": "Go into the kitchen.", "id": 1}),
        "this is not json",
        json.dumps({"text": "no instruction field"}),
        json.dumps({"instruction": "The sky is blue."}),
        json.dumps({"instruction": 12}),
        json.dumps({"instruction": "Walk between the two chairs."}),
    ]
    source = tmp_path / "in.jsonl"
    source.write_text("\n".join(lines) + "\n", encoding="utf-8")
    target = tmp_path / "out.jsonl"
    code, out, _ = _run(capsys, "decompose", "--jsonl", str(source), "--out", str(target))
    assert code == 0
    assert out == ""
    rows = [json.loads(line) for line in target.read_text(encoding="utf-8").splitlines()]
    assert len(rows) == len(lines)
    assert [r["error"] is None for r in rows] == [True, False, False, False, False, True]
    assert all(set(r) == {"instruction", "graph", "error"} for r in rows)
    assert "not JSON" in rows[1]["error"]
    assert "no 'instruction' field" in rows[2]["error"]
    assert "no movement or destination found" in rows[3]["error"]
    assert rows[1]["graph"] is None
    assert len(rows[5]["graph"]["stage 1"]["connected nodes"]) == 2


def test_jsonl_to_stdout(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    source = tmp_path / "in.jsonl"
    source.write_text('{"instruction": "Exit the room."}\n', encoding="utf-8")
    code, out, _ = _run(capsys, "decompose", "--jsonl", str(source))
    assert code == 0
    assert json.loads(out)["graph"]["stage 1"]["connected nodes"][0]["node"] == "room"


def test_long_batch_reports_progress(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    source = tmp_path / "in.jsonl"
    source.write_text('{"instruction": "Walk forward."}\n' * 250, encoding="utf-8")
    code, out, err = _run(capsys, "decompose", "--jsonl", str(source))
    assert code == 0
    assert len(out.splitlines()) == 250
    assert "250/250 lines" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["decompose"], "either TEXT or --jsonl"),
        (["decompose", "walk", "--jsonl", "x.jsonl"], "either TEXT or --jsonl"),
        (["decompose", "--jsonl", "/nonexistent/in.jsonl"], "no such file"),
        (["decompose", "walk", "--out", "o.jsonl"], "--out goes with --jsonl"),
        (["decompose", "walk", "--fallback"], "go with --decomposer llm"),
    ],
)
def test_bad_arguments_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    code, _, err = _run(capsys, *argv)
    assert code == 2
    assert message in err


def test_llm_without_configuration_exits_2(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("GCVLN_LLM_BASE_URL", raising=False)
    code, _, err = _run(capsys, "decompose", "walk forward", "--decomposer", "llm")
    assert code == 2
    assert "GCVLN_LLM_BASE_URL" in err
