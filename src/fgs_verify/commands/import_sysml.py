"""``fgs-verify import sysml FILE.sysml|DIR``: the handler behind ``import`` (see
:mod:`.import_`): parse with longeron, map (:mod:`fgs_verify.interchange.sysml_import`), print
what was skipped, write requirement, objective and case files."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path


def case_text(case, model: str) -> tuple[str, dict]:
    """YAML text and data of a case file: the exported case itself, else a stub from the
    ``new case`` template with the verification's name, doc and links."""
    import yaml

    from ..interchange.import_write import dump_yaml
    from ..verify import default_registry
    from ..verify.scaffold import case_template, schema_modeline

    loc = f"{Path(case.where.path).name}:{case.where.line}:{case.where.col}"
    if case.spec is not None:
        return (schema_modeline("case") + f"# Imported by `fgs-verify import sysml` from {loc}.\n"
                + dump_yaml(case.spec), case.spec)
    text = case_template(case.id, case.verifies, default_registry(), model=model)
    title = re.sub(r"\s+", " ", case.title).strip() or case.id
    text = text.replace("title: What this case shows", f"title: {yaml.safe_dump(title).strip()}"
                        .replace("\n...", ""), 1)
    if case.description:
        desc = yaml.safe_dump(case.description, width=88).strip().replace("\n...", "")
        text = text.replace("description: How the case verifies the linked criteria.",
                            f"description: {desc}", 1)
    head = (f"# A stub imported by `fgs-verify import sysml` from {loc}: set the scenario, "
            "the metric and\n# the assumptions, then `fgs-verify validate`.\n")
    return head + text, yaml.safe_load(text)


def import_sysml(args: argparse.Namespace) -> int:
    from ..errors import SpecError
    from ..interchange import import_write
    from ..interchange.schemas import ensure_project_schemas
    from ..interchange.sysml_import import import_models
    from ..interchange.sysml_model import parse_file, sysml_files
    from .import_finish import finish

    if args.profile or args.mapping or args.strict:
        print("fgs-verify: note: --profile, --mapping and --strict apply to reqif only",
              file=sys.stderr)
    files = sysml_files(args.file)
    issues, models = [], []
    for path in files:
        try:
            models.append(parse_file(path))
        except SpecError as exc:
            issues += exc.issues
    if issues:
        raise SpecError(issues)
    result = import_models(models, str(args.file))
    for issue in sorted(result.warnings + result.unmapped, key=lambda i: (i.path, i.line)):
        print(issue.format(), file=sys.stderr)
    print(f"fgs-verify: {len(files)} file(s) read: {len(result.requirements)} requirement(s), "
          f"{len(result.objectives)} objective(s), {len(result.cases)} verification(s); "
          f"{len(result.unmapped)} construct(s) not mapped (listed above)", file=sys.stderr)
    if not result.requirements and not result.objectives:
        raise SpecError(import_write_issue(args.file))
    root = Path(args.into or args.project)
    changes = import_write.plan(result, root, str(args.file), "import sysml")
    model = "gigabit"
    for case in result.cases:
        text, data = case_text(case, model)
        changes.append(import_write.case_change(root, case.id, text, data))
    what = (f"{len(result.requirements)} requirement(s), {len(result.objectives)} "
            f"objective(s) and {len(result.cases)} case(s) read from {args.file}")
    return finish(args, root, changes, what, ensure_project_schemas)


def import_write_issue(path):
    from ..errors import NO_PLACE, Issue

    return Issue(str(path), *NO_PLACE, "no requirement imported: the model holds no "
                                       "requirement definition or usage")
