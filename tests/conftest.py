"""Shared test fixtures (paths of the repository and its shipped model files) and the
``slow`` marker of the tests listed in :data:`SLOW`.

``pytest -m "not slow"`` is the fast subset a contributor runs before each commit;
``pytest`` (what .ci/run runs) is the whole suite. A test is slow when it takes more than
a few seconds: the wheel build and installs, whole report renders (PDF), worker processes
and Dask clusters, long simulations, numba compiles of variants the wheel does not ship,
long property tests. The list is here rather than on each test so that parallel work on
the test files does not collide; a listed name that no longer matches a test stops a
whole-suite run (rename it here too).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from session_cache import test_cache_dir

REPO_ROOT = Path(__file__).resolve().parents[1]


def _bytecode_outside_the_tree() -> Path | None:
    """With bytecode writing turned off (``PYTHONDONTWRITEBYTECODE``, ``-B``), no
    ``PYTHONPYCACHEPREFIX`` of the user's and the package imported from this checkout's
    ``src/`` (an editable install: a regular install has the bytecode pip wrote), this
    process — the session and each xdist worker, each deciding for itself — writes its
    bytecode to ``<test cache>/pycache`` (``tests/session_cache.py``; ``FGS_VERIFY_TEST_CACHE=0``:
    not at all), outside the checkout. Why: without bytecode every worker compiles every
    module and rewrites every test file's asserts again (~4 s of each worker's collection);
    the reason to turn bytecode off, a checkout without ``__pycache__`` folders, still holds.
    The bytecode is checked against its source's modification time and size at every import,
    as Python's own, so an edited file compiles anew. The processes the tests start keep the
    user's environment (no prefix: the temporary folders they run from would fill the cache,
    and a library compiled there could warn where the suite turns warnings into errors).
    Returns the folder."""
    import importlib.util

    cache = test_cache_dir()
    if cache is None or not sys.dont_write_bytecode or sys.pycache_prefix:
        return None
    spec = importlib.util.find_spec("fgs_verify")
    origin = Path(spec.origin).resolve() if spec is not None and spec.origin else None
    if origin is None or not origin.is_relative_to(REPO_ROOT / "src"):
        return None
    prefix = cache / "pycache"
    try:
        prefix.mkdir(parents=True, exist_ok=True)
    except OSError:                        # e.g. a read-only home: as the user asked
        return None
    sys.pycache_prefix = str(prefix)
    sys.dont_write_bytecode = False
    return prefix


BYTECODE_PREFIX = _bytecode_outside_the_tree()


def pytest_configure(config):
    if BYTECODE_PREFIX is not None:
        # the installed libraries are compiled again into the prefix (their own bytecode is
        # beside them), under the suite's filterwarnings = error: a library's invalid string
        # escape (a compile-time warning, DeprecationWarning before Python 3.12) would fail
        # its import; ruff's W605 checks this project's own sources for it
        for category in ("DeprecationWarning", "SyntaxWarning"):
            config.addinivalue_line("filterwarnings",
                                    f"ignore:invalid escape sequence:{category}")

#: Slow tests: a file (every test in it) or ``file::function`` (every parametrisation).
SLOW = (
    "test_wheel.py",                       # pip wheel + numba compile, fresh installs
    # each waits out a probe timeout or starts a second interpreter (~2 s of wall each;
    # together they put the fast subset over its 60 s)
    "test_dask_probe.py::test_a_silent_port_is_refused_within_the_timeout",
    "test_dask_probe.py::test_another_protocol_is_refused_and_a_dask_greeting_passes",
    # every test here typesets a PDF (Typst, 0.6-2.5 s each, ~12 s in all)
    "test_report_pdf.py",
    # the fast subset's 60 s (issue 26): what typesets a PDF or draws a set of figures
    "test_report_scale.py::test_the_pdf_prints_a_shared_drawing_once_and_refers_to_it_after",
    "test_report_figures.py::test_pdf_figures_are_vector_and_shown_at_their_design_size",
    "test_report_figures.py::test_a_case_of_two_requirements_is_shown_once_and_referenced",
    "test_report_figures.py::test_swapped_cached_figures_are_detected_redrawn_and_said_once",
    "test_report_figures.py::test_screen_rasters_are_the_painted_area_on_a_palette",
    "test_report_figures.py::test_crop_leaves_a_white_margin_and_cuts_nothing",
    "test_report_figures.py::test_the_screen_raster_agrees_with_matplotlibs_own_rendering",
    "test_report_figures.py::test_matplotlib_is_imported_lazily_and_pyplot_never",
    "test_dask_probe.py::test_run_with_a_bad_scheduler_exits_2_fast_and_creates_no_out_folder",
    "test_dask_probe.py::test_an_http_port_is_refused_naming_the_dashboard_mix_up",
    "test_overrides.py::test_override_equals_the_file_that_says_the_same",
    "test_validation_fgs_on.py",           # 840 s closed-loop example records, validations
    "test_identify_delay.py",              # an FSM identification, the general kernel loop
    "test_identify_to_verdict.py",         # init, identify, validate, run: issue 21 end to end
    "test_fsm_delay.py::test_closed_loop_with_delay_matches_interconnect",
    "test_render_worker.py",               # a second process renders PDFs
    "test_executors_dask.py",              # Dask clusters
    "test_trade_run.py",                   # trades of many short simulations
    "test_readme_commands.py::test_the_readme_runnable_blocks_run",
    "test_control_properties.py::test_command_never_exceeds_the_fsm_range",
    "test_estimation_kalman.py::test_exact_weighting_is_consistent",
    "test_estimation_kalman.py::test_kernel_filter_equals_filterpy_augmented_filter",
    "test_campaign_cache.py::test_concurrent_runs_sharing_a_cache_do_not_corrupt_it",
    "test_interchange_precommit_ci.py::test_pre_commit_try_repo_refuses_a_broken_spec",
    "test_sim_scenarios.py::test_replayed_telemetry_drives_the_loop",
    "test_cli_run.py::test_run_optics_requirements_writes_all_outputs",
    "test_cli_optics.py::test_plots_are_written",
    "test_output_set.py::test_a_rerun_with_identical_results_reuses_the_report",
    "test_output_set.py::test_pdf_is_written_and_the_note_reported",
    "test_output_set.py::test_a_reused_pdf_alone_draws_no_figure",
    "test_precompile.py::test_precompile_needs_only_the_build_dependencies",
    "test_cli_simulate.py::test_plot_writes_png_and_svg",
    "test_disturbance_compiled.py::test_moments_are_numpys_pairwise_sums_of_arbitrary_arrays",
    "test_bad_inputs.py::test_step_figures_at_the_damping_extremes_match_python_control",
    "test_report_outputs.py::test_report_command_rerenders_and_flags_stale_inputs",
    "test_spec_fuzz.py::test_loader_raises_only_spec_errors",
    "test_results_reading.py::test_fuzzed_documents_exit_0_1_or_2_and_never_pass_an_invalid_one",
    "test_interchange_roundtrip.py::test_random_requirement_sets_round_trip",
    "test_pointing_simrun.py::test_other_windows_need_the_signals",
    "test_flight_cli.py::test_analyze_text_and_plots",
    "test_init.py::test_an_initialised_project_gives_the_repository_verdicts",
    "test_trade_analysis.py::test_results_document_and_figure_kind",
    # figures drawn with matplotlib (a few seconds each)
    "test_report_figures.py::test_html_of_a_shipped_like_project_is_small_and_self_contained",
    # the shipped project run for real (two seeds a case) behind these
    "test_report_figures.py::test_every_figure_of_a_shipped_like_report_fits_its_design_canvas",
    "test_report_figures.py::test_every_requirement_still_shows_verdict_value_threshold_margin_assumptions",
    "test_identify.py::test_without_the_identify_extra_identify_names_the_install_command",
    "test_report_figures.py::test_figure_cache_returns_identical_bytes_without_drawing",
    "test_report_outputs.py::test_failed_render_leaves_the_old_report_untouched",
    "test_flight_analysis.py::test_figures_png_and_svg",
    "test_pointing_cli.py::test_text_table_and_figures",
    "test_plant_fsm.py::test_step_figures_match_python_control",
    # real runs SIGKILLed at three moments; two processes sharing a TMPDIR
    "test_kill_run.py",
    "test_scratch.py::test_the_sweep_keeps_a_running_process_s_folder_and_removes_a_killed_one",
    "test_scratch.py::test_two_concurrent_runs_share_a_tmpdir_and_leave_it_empty",
    "test_trade_fuzz.py::test_a_mutated_trade_loads_or_is_refused_with_exit_2",
    "test_robust_cases.py::test_zero_width_uncertainty_gives_the_nominal_verdict_bit_for_bit",
    "test_robust_cases.py::test_run_robust_report_draws_the_sobol_chart",
    "test_campaign_memo.py::test_the_validation_finds_every_run_it_asks_for_in_the_memo",
)


#: The longest test files, longest first (wall seconds of a whole-suite run on this 2-CPU machine,
#: with longeron's DFA, the built wheel and numba's kernels kept; the first two lead because they
#: are the longest in a machine's first session): xdist (``--dist loadfile
#: --no-loadscope-reorder``, pyproject addopts) hands files to the workers in collection order,
#: so these start first and the short files fill the end (longest-first scheduling). Otherwise
#: xdist orders files by their number of tests and a long file of few tests (the wheel, the
#: identify-to-verdict path, the killed runs) starts last and runs alone at the end. The other
#: files follow, most tests first.
LONG_FIRST = (
    "test_interchange_sysml.py",           # ~30 s; ~180 s with a cold parser (a fresh home)
    "test_wheel.py",                       # ~50 s; ~100 s building the wheel (changed sources)
    "test_identify_coverage.py",           # ~55 s: interval coverage over many identifications
    "test_readme_commands.py",             # ~40 s: the README's blocks (a whole shipped run)
    "test_kill_run.py",                    # ~35 s: real runs SIGKILLed at three moments
    "test_report_figures.py",              # ~28 s
    "test_identify_to_verdict.py",         # ~24 s: one test, identify -> validate -> run
    "test_sim_oracle.py",                  # ~4 s; ~60 s compiling numba's kernels
    "test_identify.py",                    # ~18 s
    "test_results_reading.py",
    "test_report_pdf.py",
    "test_no_verdict_by_construction.py",
    "test_executors_dask.py",
    "test_interchange_roundtrip.py",
    "test_trade_analysis.py",
    "test_render_worker.py",
    "test_bad_inputs.py",
    "test_dask_probe.py",
    "test_scratch.py",
    "test_init.py",
    "test_interchange_precommit_ci.py",
    "test_precompile.py",
    "test_trade_run.py",
)


def _schedule_order(items) -> list:
    """``items`` grouped by file: the :data:`LONG_FIRST` files first, in that order, then the
    others by descending number of tests (each file's own order kept)."""
    files: dict[str, list] = {}
    for item in items:
        files.setdefault(Path(str(item.fspath)).name, []).append(item)
    rank = {name: k for k, name in enumerate(LONG_FIRST)}
    order = sorted(files, key=lambda f: (rank.get(f, len(rank)), -len(files[f])))
    return [item for f in order for item in files[f]]


def _slow_keys(item) -> tuple[str, str]:
    path = Path(str(item.fspath)).name
    return path, f"{path}::{getattr(item, 'originalname', None) or item.name}"


def pytest_collection_modifyitems(config, items):
    used = set()
    for item in items:
        for key in _slow_keys(item):
            if key in SLOW:
                item.add_marker(pytest.mark.slow)
                used.add(key)
    whole = (all(Path(str(a)).resolve() in (REPO_ROOT, REPO_ROOT / "tests")
                 for a in config.args)
             and not config.getoption("keyword") and not config.getoption("markexpr"))
    stale = sorted(set(SLOW) - used)
    if whole and stale:
        raise pytest.UsageError(f"tests/conftest.py SLOW names no test: {', '.join(stale)}")
    stale = sorted(set(LONG_FIRST) - {Path(str(item.fspath)).name for item in items})
    if whole and stale:
        raise pytest.UsageError(f"tests/conftest.py LONG_FIRST names no file: {', '.join(stale)}")
    items[:] = _schedule_order(items)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (holds models/, requirements/, verification/)."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def superbit_path() -> Path:
    return REPO_ROOT / "models" / "superbit.yaml"


@pytest.fixture(scope="session")
def gigabit_path() -> Path:
    return REPO_ROOT / "models" / "gigabit.yaml"


@pytest.fixture(scope="session")
def superbit_plant():
    """(the shipped SuperBIT model spec, its LOS sensitivity (Jx, Jy) in arcsec/rad, its
    ``FsmModel``): the plant the loop oracle tests drive."""
    import numpy as np

    from fgs_verify.optics.los import build_los_model
    from fgs_verify.plant.fsm import build_fsm
    from fgs_verify.spec import load_model

    spec = load_model("superbit").spec
    jac = np.diag(build_los_model(spec.los).jacobian_arcsec_per_rad())
    jt = (float(jac[0]), float(jac[1]))
    return spec, jt, build_fsm(spec.fsm, jt)


@pytest.fixture(autouse=True)
def _report_in_one_process(monkeypatch):
    """The reports are rendered in the test's own process (tests monkeypatch the renderers);
    tests/test_render_worker.py checks that the second process gives the same outputs."""
    monkeypatch.setenv("FGS_VERIFY_RENDER_WORKER", "0")


@pytest.fixture(autouse=True)
def _every_note_shown(monkeypatch):
    """Design remarks shown once per project (``fgs_verify.notes_once``) are shown every time
    in the tests, whatever earlier tests recorded; tests/test_cli_small_defects.py checks the
    once-per-project behaviour."""
    monkeypatch.setenv("FGS_VERIFY_NOTES", "always")
