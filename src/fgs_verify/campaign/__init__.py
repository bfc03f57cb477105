"""Verification campaigns at scale: executors, a content-addressed result cache, freshness.

Modules (each importable on its own; nothing heavy is imported here)::

    executors   open_executor(kind, jobs, scheduler) -> Executor (.map, .warm_up);
                serial | processes | dask (optional extra)
    engine      run_scenarios([ScenarioRequest], executor=, cache=, progress=)
                -> CampaignResult (RunRecord per seed, simulated / reused counts)
    tasks       SimTask / run_task (a batch of seeds of one prepared scenario), Product
    record      RunRecord (metrics + products) and its self-checking file format
    cache       ResultCache (.fgs-verify/cache/, atomic writes, corrupt entries detected)
    fingerprint canonical content, digests, code identity, project inputs, field changes
    progress    tqdm bar on a terminal, plain lines in CI
    status      current | stale | suspect | never run per requirement and case
    diff        what changed between two results documents

Depends only downwards (``spec``, ``sim``, ``errors``); :mod:`fgs_verify.verify` uses it.
"""
