# examples/ (filled in by its own issue)
