# tests/stability: filled by its issue.
