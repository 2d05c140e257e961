"""The ``marey`` command that ``pip install`` puts on the PATH.

It is the command line of ``crates/marey-cli`` compiled into the wheel (the same program as the
binary of ``cargo install --path crates/marey-cli``): ``marey inspect Fox.glb``,
``marey fk Fox.glb --out fox.npz``, ... See ``marey --help``.
"""

from __future__ import annotations

import sys

from marey import _marey


def main() -> None:
    """Run ``marey`` on ``sys.argv`` and exit with its status (0, 1 for a user error, 2 when
    ``marey ik`` did not reach its target)."""
    # The command writes to the process's stdout and stderr directly: Python's buffers first.
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(_marey._cli_main(["marey", *sys.argv[1:]]))


if __name__ == "__main__":
    main()
