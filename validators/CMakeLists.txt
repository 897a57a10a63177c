# validators: filled in by its issue.
