"""Config layer: structured schemas (the one place of every default), validation, run-dir configs."""
