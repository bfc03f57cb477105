"""``fgs-verify init``: a ready project that verifies like the repository's own files."""

from __future__ import annotations

import json

from fgs_verify.cli import main


def test_init_writes_the_example_and_refuses_a_non_empty_folder(tmp_path, capsys):
    target = tmp_path / "proj"
    assert main(["init", str(target)]) == 0
    for rel in ("models/gigabit.yaml", "models/superbit.yaml", "requirements/GB-FGS-010.yaml",
                "requirements/_science_objectives.yaml", "verification/VC-FGS-010-01.yaml",
                ".gitignore", "README.md"):
        assert (target / rel).is_file(), rel
    assert ".fgs-verify/cache/" in (target / ".gitignore").read_text()
    assert (target / ".fgs-verify" / "schemas" / "requirement.schema.json").is_file()
    before = (target / "README.md").read_text()
    (target / "README.md").write_text("mine")
    assert main(["init", str(target)]) == 2
    assert "not empty" in capsys.readouterr().err
    assert (target / "README.md").read_text() == "mine"
    (target / "notes.txt").write_text("keep")
    assert main(["init", str(target), "--force"]) == 0
    assert (target / "README.md").read_text() == before
    assert (target / "notes.txt").read_text() == "keep"
    assert main(["--project", str(target), "validate"]) == 0


def test_init_refuses_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["init", str(f)]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_an_initialised_project_gives_the_repository_verdicts(tmp_path, repo_root):
    target = tmp_path / "proj"
    assert main(["init", str(target)]) == 0
    docs = {}
    for name, proj in (("init", target), ("repo", repo_root)):
        out = tmp_path / f"out-{name}"
        rc = main(["--project", str(proj), "run", "--quick", "--no-progress", "--format",
                   "json", "--out", str(out)])
        assert rc in (0, 1)
        docs[name] = json.loads((out / "results.json").read_text())
    def summary(doc: dict, key: str) -> dict:
        return {x["id"]: (x.get("status"), x.get("verdict"), x.get("value")) for x in doc[key]}

    for key in ("requirements", "cases"):
        assert summary(docs["init"], key) == summary(docs["repo"], key)
