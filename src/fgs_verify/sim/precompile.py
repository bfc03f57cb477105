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

#: (controller, sensors) of the shipped verification cases and of ``simulate``'s defaults
#: (``control.default_controller`` / ``default_sensors`` of the built-in models);
#: ``tests/test_precompile.py`` checks it against the project files.
VARIANTS = (("lqr", "fsc+gyro"), ("lqr", "ideal"))


def precompile() -> list[str]:
    """Run every variant once on every built-in model; returns what ran (``model/ctl/sensors``)."""
    import pickle

    from ..builtin_project import builtin_model_names, builtin_model_path
    from ..spec import load_model
    from .api import prepare_scenario, run_plan, warm_copy

    done = []
    for name in builtin_model_names():
        model = load_model(builtin_model_path(name))
        for controller, sensors in VARIANTS:
            warm = warm_copy(prepare_scenario(model, controller=controller, sensors=sensors,
                                              duration_s=310.0, use_cache=False))
            # as run here (read-only arrays) and as a worker process gets it (unpickled,
            # writeable arrays: other numba signatures)
            for plan in (warm, pickle.loads(pickle.dumps(warm))):
                for store in (False, True):
                    run_plan(plan, 0, store_signals=store)
            done.append(f"{name}/{controller}/{sensors}")
    return done


if __name__ == "__main__":
    print("precompiled " + ", ".join(precompile()))
