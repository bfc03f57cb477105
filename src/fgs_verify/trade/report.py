"""What the main report's "Trade studies" section needs, with stale results labelled.

``load_trade_results(project_root)`` finds ``reports/trades/*/trade.json``, checks each
against the current inputs by canonical content digests (the trade spec, the base case,
the model and the linked requirements: a comment or a reordering is not a change, a value
is) and returns one dict per trade::

    {"name", "title", "answer", "generated_at", "path" (trade.json),
     "stale": bool, "stale_reasons": [str], "quick_look": bool (run with --points/--runs),
     "points": int, "feasible": int, "verdict_rule": {...},
     "figures": [{"name", "path", "png": bytes}]}

A stale trade is returned with its reasons (the report labels it, never shows it as
current); an unreadable ``trade.json`` is returned as stale with the reason. With
``include_never_run``, a trade spec ``trades/NAME.yaml`` without results is returned too, as
``{"name", "title", "never_run": True}`` (after the others, by name), for the report's
"Design guidance".
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..errors import FgsVerifyError, SpecError

RESULTS_GLOB = "reports/trades/*/trade.json"


def input_changes(stored: dict, current: dict, case_label: str) -> list[str]:
    """Why the stored digests of a study (a trade, a robust case) differ from the current
    ones (empty: fresh); keys ``trade`` (when present), ``case``, ``model``,
    ``requirements``."""
    out = []
    if "trade" in current and stored.get("trade") != current["trade"]:
        out.append("the trade spec changed since it ran")
    if stored.get("case") != current["case"]:
        out.append(f"the base case {case_label} changed since it ran")
    if stored.get("model") != current["model"]:
        out.append("the model changed since it ran")
    old, new = stored.get("requirements", {}), current["requirements"]
    for rid in sorted(set(old) | set(new)):
        if old.get(rid) != new.get(rid):
            out.append(f"requirement {rid} changed since it ran")
    return out


def _figures(folder: Path, names: list[str]) -> list[dict]:
    out = []
    for name in names:
        p = folder / name
        if p.is_file():
            out.append({"name": name, "path": str(p), "png": p.read_bytes()})
    return out


def check_trade(doc: dict, root: Path, project=None) -> list[str]:
    """Why a trade result no longer matches the inputs (empty: current)."""
    from .plan import load_trade, resolve_trade_path

    name = doc.get("name", "")
    try:
        resolve_trade_path(name, root)
    except SpecError:
        return [f"trades/{name}.yaml no longer exists"]
    try:
        plan = load_trade(name, root, project=project)
    except FgsVerifyError as exc:
        first = exc.issues[0].format() if isinstance(exc, SpecError) else str(exc)
        return [f"the trade no longer validates: {first}"]
    stored = doc.get("provenance", {}).get("digests", {})
    return input_changes(stored, plan.digests, str(doc.get("base", {}).get("case") or "scenario"))


def load_trade_results(project_root: str | Path,
                       include_never_run: bool = False) -> list[dict[str, Any]]:
    """Every trade result under ``<project_root>/reports/trades/``, by name, and with
    ``include_never_run`` the trade specs without results (see above)."""
    root = Path(project_root)
    paths = sorted(root.glob(RESULTS_GLOB))
    if not paths:
        return _never_run(root, set()) if include_never_run else []
    project = None
    try:
        from ..verify.project import load_project
        project = load_project(root)
    except FgsVerifyError:
        project = None
    out = []
    for path in paths:
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
            if doc.get("schema") != "fgs-verify/trade":
                raise ValueError("not a trade results document")
        except (OSError, ValueError) as exc:
            out.append({"name": path.parent.name, "title": path.parent.name, "answer": "",
                        "path": str(path), "stale": True, "generated_at": None,
                        "stale_reasons": [f"{path} cannot be read: {exc}"], "figures": [],
                        "quick_look": False, "points": 0, "feasible": 0, "verdict_rule": {}})
            continue
        reasons = check_trade(doc, root, project)
        options = doc.get("provenance", {}).get("options", {})
        out.append({
            "name": doc.get("name", path.parent.name), "title": doc.get("title", ""),
            "answer": doc.get("answer", ""), "generated_at": doc.get("generated_at"),
            "path": str(path), "stale": bool(reasons), "stale_reasons": reasons,
            "quick_look": bool(options.get("points") or options.get("runs")),
            "points": len(doc.get("points", [])), "feasible": len(doc.get("feasible", [])),
            "verdict_rule": doc.get("verdict_rule", {}),
            "figures": _figures(path.parent, doc.get("figures", [])),
        })
    if include_never_run:
        out += _never_run(root, {t["name"] for t in out})
    return out


def _never_run(root: Path, ran: set[str]) -> list[dict[str, Any]]:
    """The trade specs under ``root/trades`` that have no results (their title if it can be
    read; the spec is validated when it is run, not here)."""
    import yaml

    out = []
    for spec in sorted((root / "trades").glob("*.yaml")):
        if spec.stem in ran:
            continue
        try:
            data = yaml.safe_load(spec.read_text(encoding="utf-8"))
            title = data.get("title") if isinstance(data, dict) else None
        except (OSError, UnicodeDecodeError, yaml.YAMLError):
            title = None
        out.append({"name": spec.stem, "title": title if isinstance(title, str) else spec.stem,
                    "never_run": True})
    return out
