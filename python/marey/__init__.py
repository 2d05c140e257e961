"""marey: character-animation kinematics.

``marey.Rotation``, ``marey.Slerp`` and ``marey.RotationSpline`` are drop-in replacements for
their namesakes in ``scipy.spatial.transform``, computed by marey's Rust engine; the curve classes
(``marey.HermiteCurve``, ``marey.CatmullRom``, ...) are called like ``scipy.interpolate.CubicSpline``.
"""

from . import _curves, _ik, _interp, _rotation, _scene, _skin
from ._curves import *  # noqa: F401,F403
from ._ik import *  # noqa: F401,F403
from ._interp import *  # noqa: F401,F403
from ._marey import __version__
from ._rotation import *  # noqa: F401,F403
from ._scene import *  # noqa: F401,F403
from ._skin import *  # noqa: F401,F403

__all__ = [
    "__version__",
    *_rotation.__all__,
    *_interp.__all__,
    *_curves.__all__,
    *_scene.__all__,
    *_skin.__all__,
    *_ik.__all__,
]
