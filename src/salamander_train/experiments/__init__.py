"""The experiment pipeline: record a trained run's evaluations, and regenerate docs/REPORT.md.

`record` evaluates a run's checkpoint the paper's ways and stores the results as a small record
(experiments/<method>_seed<N>/); `report` reads committed records only and writes the report
with its tables and figures, so every number there traces back to a record.
"""
