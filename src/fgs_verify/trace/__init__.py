"""What a run leaves behind and how fresh it is: the results document's typed model and
schema (``document``), the one loader of a results.json on disk (``reading``), provenance
stamps (``provenance``), the project's input files walked once with one content digest
(``inputs``), ``status`` (freshness against the project now) and ``diff`` (two results
documents). Below ``verify`` (which builds the document) and above ``campaign`` (whose code
identity it records)."""
