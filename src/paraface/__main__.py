"""``python -m paraface`` is the ``paraface`` command."""

from paraface.cli import main

main()
