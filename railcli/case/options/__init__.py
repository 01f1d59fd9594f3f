"""Per-analysis option tables (``[analysis.<name>]``), one module per analysis."""
