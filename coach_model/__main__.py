"""``python -m coach_model``: the same as the ``coach-model`` command."""

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
