"""python -m d3d9emu: the d3d9emu command (d3d9emu/cli.py)."""
import sys

from .cli import main

sys.exit(main())
