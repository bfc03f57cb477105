"""Robust verification: verdicts over uncertain parameters and varied disturbances (issue 22).

* :mod:`.design`: space-filling designs of the unit cube (Sobol, Latin hypercube) mapped
  through the model's ``uncertainty:`` distributions to parameter values and ``--set``
  overrides;
* :mod:`.compliance`: the probability of compliance over parameter samples x seeds with its
  one-sided Clopper–Pearson bound;
* :mod:`.sensitivity`: Sobol first-order and total indices with bootstrap intervals (SALib);
* :mod:`.worst_case`: a bounded search for the worst margin (differential evolution started
  from the design's worst points).

The pure numerical parts depend only on numpy / scipy (SALib for the Sobol indices, an
optional extra); running the cases goes through the campaign engine like every simulation.
"""
