# netem/ (filled in by its own issue)
