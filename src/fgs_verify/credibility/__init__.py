"""Credibility of every verdict (issue 21): parameter pedigree counts, validation coverage
and a NASA-STD-7009A-style factor table per requirement, computed from the results and the
project (:mod:`.table`); the identified models' source files for ``status``
(:mod:`.sources`); the report's rows (:mod:`.rows`)."""
