"""Run artefacts: checkpoints (one resolver), CSV logs and plots under a run directory."""
