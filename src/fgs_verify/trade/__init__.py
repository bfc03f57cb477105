"""Trade studies: design-space exploration with confidence-bounded verdicts.

* :mod:`.spec`: the ``trades/*.yaml`` schema (:class:`TradeSpec`);
* :mod:`.plan`: a trade checked against the project: :func:`load_trade` -> ``TradePlan``;
* :mod:`.factors`, :mod:`.expressions`: what factors change; the design points;
* :mod:`.evaluate`: points evaluated through :func:`fgs_verify.verify.runner.run_cases`;
* :mod:`.verdict`: a point's Clopper-Pearson verdict and its deciding statistics;
* :mod:`.analysis`: feasible region, boundary, sensitivities, cheapest point;
* :mod:`.results`, :mod:`.figures`, :mod:`.run`: ``trade.json``, ``trade.csv``, figures;
* :mod:`.report`: trade results for the main report, stale ones labelled.

Depends on ``spec``, ``verify``, ``pointing`` and ``sim`` (through the runner); never on
``commands`` or ``report``. Import the submodules directly (this package imports nothing
heavy).
"""
