"""Shared foundations: typed parameter reads, the strict YAML reader, the action-map file,
and every write into the data directory. Imports nothing else from sk_tracking."""
