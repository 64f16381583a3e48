# tests/robustness: filled by its issue.
