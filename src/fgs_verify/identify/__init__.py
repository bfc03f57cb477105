"""System identification from measured telemetry (issue 21).

Each module fits the model's own structure to one kind of record and returns
:class:`~fgs_verify.identify.result.Identified` values keyed by their ``--set`` paths:

* :mod:`.fsm`: the 4-state FSM (natural frequency, damping, cross-coupling, delay) from
  ``fsm_command`` / ``fsm_angle`` bench records, grey-box output-error fit;
* :mod:`.gyro`: ARW, Gauss-Markov bias (std, correlation time) and rate random walk from the
  overlapping Allan variance of a static gyro record;
* :mod:`.fsc`: frame-rate distribution, centroid noise (FSC1 - FSC2) and latency (lag to the
  integrated gyro) from flight records;
* :mod:`.disturbance`: the jitter spectrum (lines, drift, floor, level) from FGS-off records,
  Whittle likelihood;
* :mod:`.model_out`: the base model with the identified values and their pedigree, as YAML;
* :mod:`.run`: which of the above a file's sensors allow, and the checks on every record.
"""
