"""Subcommands of ``python -m sk_tracking`` (see sk_tracking.cli)."""
