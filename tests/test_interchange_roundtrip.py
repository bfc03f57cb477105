"""Round trips: export -> import reproduces every requirement's normative content (the
shipped project exactly, random requirement sets up to the documented white-space
normalisation); import -> export -> import is stable on every tool-shaped fixture."""

from __future__ import annotations

import shutil
import string
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.interchange.mapping import load_mapping
from fgs_verify.interchange.reqif_export import export_project
from fgs_verify.interchange.reqif_import import import_documents
from fgs_verify.interchange.reqif_read import parse_reqif_bytes, read_reqif
from fgs_verify.interchange.xhtml import normalize_line, normalize_text
from fgs_verify.verify import load_project
from fgs_verify.verify.schema import Criterion

from verify_builders import REPO

FIX = Path(__file__).parent / "fixtures" / "reqif"
NORMATIVE = ("id", "title", "statement", "rationale", "source", "notes", "parents", "method",
             "status", "tags", "criteria")


def reimport(project) -> dict:
    data, _ = export_project(project)
    result = import_documents([parse_reqif_bytes(data, "export.reqif")], load_mapping())
    return {"requirements": {r.id: r for r in result.requirements},
            "objectives": {r.id: r for r in result.objectives}}


def test_shipped_project_round_trips_exactly():
    project = load_project(REPO)
    back = reimport(project)
    assert sorted(back["requirements"]) == sorted(project.requirements)
    for rid, r in project.requirements.items():
        imported = back["requirements"][rid].data
        spec = r.spec.model_dump()
        for key in NORMATIVE:
            if key == "criteria":
                assert [Criterion.model_validate(c) for c in imported["criteria"]] \
                    == list(r.spec.criteria)
            else:
                assert imported.get(key, type(spec[key])()) == spec[key], (rid, key)
    assert {o: (x.data["title"], x.data.get("statement", ""), x.parents)
            for o, x in back["objectives"].items()} == {
        o: (x.title, x.statement, list(x.parents)) for o, x in project.objectives.items()}


FIXTURES = [("doors9_classic.reqif", ["--profile", "doors"]),
            ("doors_next.reqifz", ["--profile", "doors"]),
            ("polarion.reqif", ["--profile", "polarion"]),
            ("reqif_studio.reqif", []),
            ("enterprise_architect.reqif", ["--mapping", str(FIX / "ea_mapping.yaml")])]


@pytest.mark.parametrize("name, args", FIXTURES, ids=[f for f, _ in FIXTURES])
def test_import_export_import_is_stable(name, args, tmp_path):
    first = tmp_path / "first"
    assert main(["import", "reqif", str(FIX / name), "--into", str(first), *args]) == 0
    (first / "verification").mkdir()
    project = load_project(first)
    assert project.errors == []
    out = tmp_path / "export.reqif"
    assert main(["--project", str(first), "export", "reqif", str(out)]) == 0
    second = tmp_path / "second"
    assert main(["import", "reqif", str(out), "--into", str(second)]) == 0
    for path in sorted((first / "requirements").glob("*.yaml")):
        again = second / "requirements" / path.name
        assert yaml.safe_load(again.read_text()) == yaml.safe_load(path.read_text()), path.name
    assert sorted(p.name for p in (second / "requirements").glob("*.yaml")) == sorted(
        p.name for p in (first / "requirements").glob("*.yaml"))
    # and importing the export into the first project changes nothing
    assert main(["import", "reqif", str(out), "--into", str(first)]) == 0


# -- random requirement sets ------------------------------------------------------------------

CHARS = list(string.ascii_letters + string.digits + " -|.,:;*#()<>&\"'/") + list(
    "µ±°–ΩλΣ中文😀\u00a0")
LINE = st.text(alphabet=st.sampled_from(CHARS + ["\t"]), min_size=1, max_size=30).filter(
    normalize_line)
TEXT = st.text(alphabet=st.sampled_from(CHARS + ["\n", "\t", " "]), min_size=1,
               max_size=120).filter(normalize_text)
IDS = st.from_regex(r"[A-Z][A-Z0-9]{0,3}(-[A-Z0-9]{1,3}){1,2}", fullmatch=True)
CRITERION_ID = st.from_regex(r"[a-z][a-z0-9]{0,5}", fullmatch=True)
CRITERION = st.fixed_dictionaries({
    "id": CRITERION_ID,
    "metric": st.just("los_residual_std"),
    "operator": st.sampled_from(["<", "<=", ">", ">="]),
    "threshold": st.sampled_from(["0.03 arcsec", "30 mas", "25.5 mas"]),
}, optional={"description": LINE, "conditions": st.just({"axis": "both-max"})}) | \
    st.fixed_dictionaries({        # an ECSS pointing-index criterion (more fields)
        "id": CRITERION_ID, "metric": st.just("pointing_index"), "operator": st.just("<"),
        "threshold": st.just("5 mas"), "index": st.sampled_from(["MPE", "RPE"]),
        "window_s": st.floats(0.5, 100.0),
    }, optional={"placement": st.just("disjoint"),
                 "probability": st.just(0.95), "confidence": st.just(0.9),
                 "interpretation": st.sampled_from(["temporal", "ensemble", "mixed"])}).filter(
        lambda c: ("probability" in c) == ("confidence" in c) == ("interpretation" in c))
ATTR_VALUE = st.one_of(TEXT, st.integers(-10**6, 10**6), st.booleans(),
                       st.floats(-1e6, 1e6, allow_nan=False).filter(lambda f: f != int(f)),
                       st.lists(LINE.map(normalize_line), min_size=1, max_size=3))
ATTR_NAME = st.text(alphabet=st.sampled_from(list(string.ascii_letters + " _-.")),
                    min_size=1, max_size=12).map(str.strip).filter(
    lambda n: n and not n.startswith(("ReqIF.", "fgs.")) and n != "original id")


@st.composite
def requirement_sets(draw):
    ids = draw(st.lists(IDS, min_size=1, max_size=5, unique=True))
    objectives = draw(st.lists(IDS.map(lambda i: "SCI-" + i), min_size=1, max_size=2,
                               unique=True).filter(lambda o: not set(o) & set(ids)))
    reqs = []
    for i, rid in enumerate(ids):
        parents = draw(st.lists(st.sampled_from(objectives + ids[:i]), max_size=3,
                                unique=True))
        criteria = draw(st.lists(CRITERION, max_size=2, unique_by=lambda c: c["id"]))
        status = draw(st.sampled_from(["proposed", "approved", "deprecated", "draft"])
                      if criteria else st.just("draft"))
        req = {"id": rid, "title": draw(LINE), "statement": draw(TEXT),
               "method": draw(st.sampled_from(["analysis", "test", "inspection",
                                               "demonstration"])),
               "status": status, "parents": parents}
        for key, strategy in (("rationale", TEXT), ("source", LINE), ("notes", TEXT)):
            if draw(st.booleans()):
                req[key] = draw(strategy)
        if draw(st.booleans()):
            req["tags"] = draw(st.lists(LINE.map(normalize_line), min_size=1, max_size=3,
                                        unique=True))
        if criteria:
            req["criteria"] = criteria
        attrs = draw(st.dictionaries(ATTR_NAME, ATTR_VALUE, max_size=3))
        if attrs:
            req["attributes"] = attrs
        reqs.append(req)
    return objectives, reqs


def _expected(req: dict) -> dict:
    out = {"id": req["id"], "title": normalize_line(req["title"]),
           "statement": normalize_text(req["statement"]), "parents": req["parents"],
           "method": req["method"], "status": req["status"]}
    for key in ("rationale", "notes"):
        if key in req and normalize_text(req[key]):
            out[key] = normalize_text(req[key])
    if "source" in req:
        out["source"] = normalize_line(req["source"])
    if req.get("tags"):
        out["tags"] = req["tags"]
    if req.get("criteria"):
        out["criteria"] = [Criterion.model_validate(c) for c in req["criteria"]]
    attrs = {}
    for name, value in req.get("attributes", {}).items():
        if isinstance(value, str):
            if not normalize_text(value):
                continue
            value = value if not any(c in value for c in "\t\n\r") else normalize_text(value)
        attrs[name] = value
    if attrs:
        out["attributes"] = attrs
    return out


def random_project(root: Path, objectives: list[str], reqs: list[dict]):
    """``(root, project)``: a project folder holding ``objectives`` and ``reqs``."""
    (root / "requirements").mkdir()
    (root / "verification").mkdir()
    (root / "requirements" / "_science_objectives.yaml").write_text(yaml.safe_dump(
        {"objectives": [{"id": o, "title": f"Objective {o}"} for o in objectives]}))
    for req in reqs:
        (root / "requirements" / f"{req['id']}.yaml").write_text(
            yaml.safe_dump(req, allow_unicode=True, sort_keys=False), encoding="utf-8")
    project = load_project(root)
    assert project.errors == []
    return root, project


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(requirement_sets())
def test_random_requirement_sets_round_trip(tmp_path_factory, sets):
    objectives, reqs = sets
    root, project = random_project(tmp_path_factory.mktemp("rt"), objectives, reqs)
    back = reimport(project)
    assert sorted(back["requirements"]) == sorted(r["id"] for r in reqs)
    for req in reqs:
        got = dict(back["requirements"][req["id"]].data)
        got.setdefault("parents", [])
        if "criteria" in got:
            got["criteria"] = [Criterion.model_validate(c) for c in got["criteria"]]
        assert got == _expected(req)
    shutil.rmtree(root)


def test_reqifz_import_reads_every_document(tmp_path):
    assert len(read_reqif(FIX / "doors_next.reqifz")) == 1


def test_importing_the_export_into_the_project_itself_changes_nothing(tmp_path, capsys):
    for folder in ("requirements", "verification", "models"):
        shutil.copytree(REPO / folder, tmp_path / folder)
    before = {p: p.read_bytes() for p in (tmp_path / "requirements").glob("*.yaml")}
    out = tmp_path / "gigabit.reqifz"
    assert main(["--project", str(tmp_path), "export", "reqif", str(out)]) == 0
    capsys.readouterr()
    assert main(["import", "reqif", str(out), "--into", str(tmp_path)]) == 0
    n = len(before)
    assert f"0 new file(s), 0 changed, {n} unchanged" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in (tmp_path / "requirements").glob("*.yaml")} == before
