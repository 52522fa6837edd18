"""Parameter studies of the coach: sensitivities, the thesis's comparisons, sweeps."""
