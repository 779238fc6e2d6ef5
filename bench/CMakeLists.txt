# bench/ (filled in by its own issue)
