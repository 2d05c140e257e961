# Stubs of the compiled module `marey._marey`, checked against the binary by `mypy.stubtest`.
# Each section belongs to one binding file of crates/marey-py/src/.
import numpy as np
import numpy.typing as npt

__version__: str

# --- rotation.rs ---------------------------------------------------------------------------

# --- interp.rs -----------------------------------------------------------------------------

# --- curves.rs -----------------------------------------------------------------------------
