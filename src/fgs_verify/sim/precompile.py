"""Compile the numba kernels the shipped project uses into numba's cache.

``python -m fgs_verify.sim.precompile`` runs a short warm-up copy (:func:`~.api.warm_copy`) of
each (controller, sensors) variant of :data:`VARIANTS` on every built-in model, metrics-only
and with stored signals, in this process and as a worker process gets the plan (pickled), as
the campaign engine warms its plans. The wheel build (``build_backend/``) runs it against the
built package and ships the cache files numba writes next to the sources
(``__pycache__/*.nbi|nbc``), so the first ``fgs-verify run`` or ``simulate`` after
``pip install .`` loads the kernels instead of compiling them.
"""

from __future__ import annotations

#: (controller, sensors) of the shipped verification and validation cases and of
#: ``simulate``'s defaults (``control.default_controller`` / ``default_sensors`` of the
#: built-in models); ``tests/test_precompile.py`` checks it against the project files. The
#: SuperBIT validation cases fly the P controller (A-VAL-03): without ("p", "fsc+gyro") the
#: first ``run`` after ``pip install .`` compiled the P loop's kernel (~20 s).
VARIANTS = (("lqr", "fsc+gyro"), ("lqr", "ideal"), ("p", "fsc+gyro"))


def _variant_plans(pickled_only: bool, use_cache: bool):
    """(``model/ctl/sensors``, [warm-up plans]) for every variant on every built-in model:
    the plan as run in this process (read-only arrays) and as a worker process gets it
    (unpickled, writeable arrays: other numba signatures), or the latter only.
    ``use_cache``: controller designs from / into the design cache (see
    :mod:`fgs_verify.control.cache`)."""
    import pickle

    from ..builtin_project import builtin_model_names, builtin_model_path
    from ..spec import load_model
    from .api import prepare_scenario, warm_copy

    for name in builtin_model_names():
        model = load_model(builtin_model_path(name))
        for controller, sensors in VARIANTS:
            warm = warm_copy(prepare_scenario(model, controller=controller, sensors=sensors,
                                              duration_s=310.0, use_cache=use_cache))
            unpickled = pickle.loads(pickle.dumps(warm))
            yield (f"{name}/{controller}/{sensors}",
                   [unpickled] if pickled_only else [warm, unpickled])


def _run_each(plans) -> None:
    """Run each plan once metrics-only and once with stored signals (both kernel forms)."""
    from .api import run_plan

    for plan in plans:
        for store in (False, True):
            run_plan(plan, 0, store_signals=store)


def precompile() -> list[str]:
    """Run every variant once on every built-in model; returns what ran (``model/ctl/sensors``)."""
    done = []
    for label, plans in _variant_plans(pickled_only=False, use_cache=False):
        _run_each(plans)
        done.append(label)
    return done


def load_for_workers() -> None:
    """Load (or compile) the kernels of :data:`VARIANTS` as worker processes run them, e.g.
    in the fork server before it forks any worker: every worker then starts with them
    (~0.5-0.9 s of loading each, paid once). Failures are ignored: this is an optimisation,
    a worker loads what it needs itself."""
    try:
        for _label, plans in _variant_plans(pickled_only=True, use_cache=True):
            _run_each(plans)
    except Exception:
        pass


if __name__ == "__main__":
    print("precompiled " + ", ".join(precompile()))
