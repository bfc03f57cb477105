"""Interchange with the requirements ecosystem.

* :mod:`.reqif_export` / :mod:`.reqif_import`: OMG ReqIF 1.2 files (``.reqif``, ``.reqifz``)
  written and read with the ``reqif`` library; :mod:`.mapping` loads the import mapping
  profiles shipped in ``mappings/`` (``reqif-ig``, ``doors``, ``polarion``) or a user file.
* :mod:`.xhtml`: ReqIF XHTML <-> plain text (lists and tables rendered readably).
* :mod:`.schemas`: JSON Schemas of the YAML specs, generated from the pydantic models.

Depends only on ``spec`` and ``verify`` (never on ``commands`` or ``report``); ``reqif``
and ``lxml`` are imported by the modules that need them, not here.
"""
