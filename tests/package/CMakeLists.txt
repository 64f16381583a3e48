# tests/package: filled by its issue.
