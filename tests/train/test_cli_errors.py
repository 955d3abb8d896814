"""`eval` and `export` on missing, truncated and foreign files: one clear line, exit 2, no output."""

import json

import pytest
import torch
from train_cli import cli

from salamander_train.__main__ import main


@pytest.fixture
def bad_files(tmp_path, smoke_checkpoint):
    truncated = tmp_path / "model_truncated.pt"
    truncated.write_bytes(smoke_checkpoint.read_bytes()[:100])
    text = tmp_path / "notes.txt"
    text.write_text("not a checkpoint\n")
    foreign_json = tmp_path / "config.json"
    foreign_json.write_text(json.dumps({"format": "something-else"}))
    other_torch = tmp_path / "model_other.pt"
    torch.save({"weights": torch.zeros(3)}, other_torch)
    tensor_only = tmp_path / "tensor.pt"
    torch.save(torch.zeros(4, 4), tensor_only)
    wrong_width = tmp_path / "model_wide.pt"
    torch.save({"actor_state_dict": {"mlp.0.weight": torch.zeros(8, 33), "mlp.0.bias": torch.zeros(8)}},
               wrong_width)
    policy_dir = tmp_path / "foreign_policy"
    policy_dir.mkdir()
    (policy_dir / "policy.json").write_text(json.dumps({"format": "other"}))
    (policy_dir / "policy.pt").write_bytes(b"junk")
    return {"missing": tmp_path / "model_404.pt", "truncated": truncated, "text": text,
            "json": foreign_json, "torch_other": other_torch, "tensor": tensor_only,
            "wrong_width": wrong_width, "policy_dir": policy_dir}


CASES = ["missing", "truncated", "text", "json", "torch_other", "tensor", "wrong_width", "policy_dir"]


def _run_main(argv, capsys) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code, capsys.readouterr().err


@pytest.mark.parametrize("case", CASES)
def test_eval_refuses(case, bad_files, tmp_path, capsys):
    path, out = bad_files[case], tmp_path / "eval.json"
    code, err = _run_main(["eval", "--checkpoint", str(path), "--gaits", "1", "--episodes", "1",
                           "--duration", "1", "--json", str(out)], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and path.name in lines[0]
    assert not out.exists() and not list(tmp_path.glob(".eval.json*"))


@pytest.mark.parametrize("case", [c for c in CASES if c != "policy_dir"])
def test_export_refuses(case, bad_files, tmp_path, capsys):
    path, out = bad_files[case], tmp_path / "exported"
    code, err = _run_main(["export", "--checkpoint", str(path), "--out", str(out)], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and str(path) in lines[0]
    assert not out.exists()


def test_exit_code_through_python_m(tmp_path):
    missing = tmp_path / "nothing_here.pt"
    r = cli("eval", "--checkpoint", str(missing), "--json", str(tmp_path / "e.json"))
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().splitlines() == [f"error: {missing}: checkpoint not found"]
    assert not (tmp_path / "e.json").exists()
