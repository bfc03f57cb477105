"""Model validation (ASME V&V 20): a model's prediction against a measured record or a
published figure, metric by metric, as E = S - D with its validation uncertainty u_val and a
verdict against a stated tolerance (:mod:`.compare`); validation cases
(``validation/*.yaml``, ``method: validation``: :mod:`.cases`)."""
