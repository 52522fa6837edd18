"""``python -m coach_model``: the same as the ``coach-model`` command."""

from .cli import main

raise SystemExit(main())
