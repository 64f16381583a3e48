# tests/metrics: filled by its issue.
