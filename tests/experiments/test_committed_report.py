"""docs/REPORT.md is what `experiment report` makes of the committed records, to the byte."""

from pathlib import Path

from salamander_train.experiments.report import write_report

ROOT = Path(__file__).resolve().parents[2]


def test_committed_report_is_regenerated_from_the_committed_records(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)  # the report names the records' folder as given: experiments/
    out = write_report(Path("experiments"), tmp_path / "REPORT.md")
    committed = (ROOT / "docs" / "REPORT.md").read_text()
    assert out.read_text() == committed, (
        "docs/REPORT.md is stale: python -m salamander_train experiment report --experiments "
        "experiments --out docs/REPORT.md")
    assert sorted(p.name for p in (tmp_path / "figures").glob("*.png")) == sorted(
        p.name for p in (ROOT / "docs" / "figures").glob("*.png"))
