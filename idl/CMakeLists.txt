# idl/ (filled in by its own issue)
