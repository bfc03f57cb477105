"""The README's commands run as written: every ```bash block of README.md is marked either
``<!-- runnable -->`` (the test runs each of its commands, in order, in a temporary copy of
the shipped project) or ``<!-- not runnable: why -->`` (a synopsis with [optional] parts, an
install, a remote cluster); and every command the ``--help`` epilogs give as an example runs.

A command passes when it exits 0, or 1 where 1 is a verdict (``run``: a requirement not
verified, as the shipped Phase-A assumptions give; ``status``, ``diff``, ``trade``), never 2
(invalid input, e.g. a missing required option) or 3.
"""

from __future__ import annotations

import argparse
import contextlib
import re
import shlex
import shutil
from pathlib import Path

import pytest

from fgs_verify.cli import build_parser, main

REPO = Path(__file__).resolve().parents[1]
RUNNABLE = "<!-- runnable -->"
NOT_RUNNABLE = re.compile(r"<!-- not runnable: .+ -->")
#: Subcommands whose exit code 1 is a verdict, not an error.
VERDICT_EXITS = {"run", "status", "diff", "trade"}


def bash_blocks(text: str) -> list[tuple[int, str, list[str]]]:
    """(line number, the marker line above, command lines) of every ```bash block; a
    command continued with a trailing backslash is one line."""
    lines = text.splitlines()
    out = []
    i = 0
    while i < len(lines):
        if lines[i].strip() == "```bash":
            start, marker = i + 1, (lines[i - 1].strip() if i else "")
            body = []
            i += 1
            while lines[i].strip() != "```":
                body.append(lines[i])
                i += 1
            commands, pending = [], ""
            for line in body:
                if line.rstrip().endswith("\\"):
                    pending += line.rstrip()[:-1] + " "
                    continue
                commands.append((pending + line).strip())
                pending = ""
            out.append((start, marker, [c for c in commands if c]))
        i += 1
    return out


def run_command(line: str) -> tuple[int, str]:
    """Run one ``fgs-verify ...`` line in this process (``> FILE`` redirects stdout);
    returns (exit code, the subcommand)."""
    words = shlex.split(line, comments=True)
    assert words and words[0] == "fgs-verify", f"not an fgs-verify command: {line!r}"
    target = None
    if ">" in words:
        k = words.index(">")
        words, target = words[:k], words[k + 1]
    argv = words[1:]
    sub = next((w for w in argv if not w.startswith("-") and w not in (
        argv[argv.index("--project") + 1] if "--project" in argv else "",)), "")
    with contextlib.ExitStack() as stack:
        if target:
            fh = stack.enter_context(open(target, "w", encoding="utf-8"))
            stack.enter_context(contextlib.redirect_stdout(fh))
        code = main(argv)
    return code, sub


def check(code: int, sub: str, line: str) -> None:
    allowed = (0, 1) if sub in VERDICT_EXITS else (0,)
    assert code in allowed, f"{line!r} exited {code}"


@pytest.fixture
def project_copy(tmp_path, monkeypatch):
    """A copy of the shipped project as the current folder, with its own result cache."""
    for name in ("models", "requirements", "verification", "trades"):
        shutil.copytree(REPO / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("FGS_VERIFY_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path


def test_every_bash_block_of_the_readme_is_marked():
    blocks = bash_blocks((REPO / "README.md").read_text(encoding="utf-8"))
    assert len(blocks) >= 10
    unmarked = [n for n, marker, _ in blocks
                if marker != RUNNABLE and not NOT_RUNNABLE.fullmatch(marker)]
    assert unmarked == [], f"README.md lines {unmarked}: mark the block runnable or say why not"
    assert sum(marker == RUNNABLE for _, marker, _ in blocks) >= 4


@pytest.mark.slow
def test_the_readme_runnable_blocks_run(project_copy, capsys):
    blocks = [(n, cmds) for n, marker, cmds in bash_blocks(
        (REPO / "README.md").read_text(encoding="utf-8")) if marker == RUNNABLE]
    ran = 0
    for n, commands in blocks:
        for line in commands:
            code, sub = run_command(line)
            err = capsys.readouterr().err
            assert "Traceback" not in err, err
            check(code, sub, f"README.md:{n}: {line}")
            ran += 1
    assert ran >= 8
    # what the blocks promise
    assert (project_copy / "myproject" / "reports" / "report.pdf").is_file()
    assert (project_copy / "flight.csv").is_file() and (project_copy / "run.npz").is_file()


def _epilogs(parser: argparse.ArgumentParser):
    if parser.epilog:
        yield parser.epilog
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for p in action.choices.values():
                yield from _epilogs(p)


def epilog_commands() -> list[str]:
    """The example commands of every --help epilog: ``Examples: CMD; CMD (comment).`` and
    ``'fgs-verify COMMAND --help'`` (for every COMMAND)."""
    parser = build_parser()
    out = []
    for text in _epilogs(parser):
        for m in re.finditer(r"Examples?: (.*?)\.(?:\s|$)", text):
            for cmd in m.group(1).split("; "):
                out.append(re.sub(r"\s*\([^)]*\)\s*$", "", cmd).strip())
        for m in re.finditer(r"'(fgs-verify [^']+)'", text):
            out.append(m.group(1))
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    expanded = []
    for cmd in out:
        if "COMMAND" in cmd:
            expanded += [cmd.replace("COMMAND", name) for name in commands.choices]
        else:
            expanded.append(cmd)
    return expanded


def test_every_command_of_the_help_epilogs_runs(project_copy, capsys):
    commands = epilog_commands()
    assert "fgs-verify schema --out .fgs-verify/schemas" in commands
    assert "fgs-verify run --help" in commands
    for line in commands:
        try:
            code, sub = run_command(line)
        except SystemExit as exc:          # --help exits 0 through argparse
            code, sub = int(exc.code or 0), ""
        capsys.readouterr()
        check(code, sub, line)
    assert (project_copy / "requirement.schema.json").stat().st_size > 1000
    assert (project_copy / ".fgs-verify" / "schemas" / "case.schema.json").is_file()
