# Stubs of the compiled module `marey._marey`, checked against the binary by `mypy.stubtest`.
# Each section belongs to one binding file of crates/marey-py/src/.
import numpy as np
import numpy.typing as npt

__version__: str

# --- rotation.rs ---------------------------------------------------------------------------

_F64 = npt.NDArray[np.float64]

def normalize_quats(q: _F64) -> None: ...
def canonicalize_quats(q: _F64) -> None: ...
def make_hemisphere_continuous(q: _F64, sequences: int) -> None: ...
def quats_from_euler(seq: str, angles: _F64, out: _F64) -> None: ...
def quats_to_euler(
    seq: str, q: _F64, out: _F64, gimbal: npt.NDArray[np.bool_] | None = None
) -> None: ...
def euler_make_continuous(seq: str, angles: _F64, sequences: int) -> None: ...
def quats_from_matrices(m: _F64, out: _F64, assume_valid: bool) -> None: ...
def quats_to_matrices(x: _F64, out: _F64) -> None: ...
def quats_from_rotvecs(x: _F64, out: _F64) -> None: ...
def quats_to_rotvecs(x: _F64, out: _F64) -> None: ...
def quats_from_mrps(x: _F64, out: _F64) -> None: ...
def quats_to_mrps(x: _F64, out: _F64) -> None: ...
def compose_quats(a: _F64, b: _F64, out: _F64) -> None: ...
def rotate_vectors(q: _F64, v: _F64, out: _F64, inverse: bool) -> None: ...
def magnitudes(q: _F64, out: _F64) -> None: ...
def pow_quats(q: _F64, n: float, out: _F64) -> None: ...
def mean_quats(q: _F64, weights: _F64 | None, out: _F64) -> None: ...
def align_vectors(a: _F64, b: _F64, weights: _F64 | None) -> tuple[_F64, float, _F64]: ...

# --- interp.rs -----------------------------------------------------------------------------

from typing import final

@final
class SlerpCore:
    def __new__(
        cls, times: npt.NDArray[np.float64], quats: npt.NDArray[np.float64], long: bool
    ) -> SlerpCore: ...
    def eval(
        self, times: npt.NDArray[np.float64], out: npt.NDArray[np.float64], extrapolate: str
    ) -> None: ...
    def eval_angular_velocity(
        self,
        times: npt.NDArray[np.float64],
        out: npt.NDArray[np.float64],
        frame_: str,
        extrapolate: str,
    ) -> None: ...

@final
class RotationSplineCore:
    def __new__(
        cls, times: npt.NDArray[np.float64], quats: npt.NDArray[np.float64]
    ) -> RotationSplineCore: ...
    def eval(
        self, times: npt.NDArray[np.float64], out: npt.NDArray[np.float64], extrapolate: str
    ) -> None: ...
    def eval_derivative(
        self,
        times: npt.NDArray[np.float64],
        out: npt.NDArray[np.float64],
        order: int,
        frame_: str,
        extrapolate: str,
    ) -> None: ...
    @property
    def iterations(self) -> int: ...

@final
class SquadCore:
    def __new__(
        cls, times: npt.NDArray[np.float64], quats: npt.NDArray[np.float64]
    ) -> SquadCore: ...
    def eval(
        self, times: npt.NDArray[np.float64], out: npt.NDArray[np.float64], extrapolate: str
    ) -> None: ...
    def eval_angular_velocity(
        self,
        times: npt.NDArray[np.float64],
        out: npt.NDArray[np.float64],
        frame_: str,
        extrapolate: str,
    ) -> None: ...

def interpolate_pair(
    method: str,
    q0: npt.NDArray[np.float64],
    q1: npt.NDArray[np.float64],
    a: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
    omega: npt.NDArray[np.float64] | None = None,
    long: bool = False,
) -> None: ...

# --- curves.rs -----------------------------------------------------------------------------

from typing import final as _final

_CF = npt.NDArray[np.float64]

@_final
class CurveCore:
    @staticmethod
    def step(times: _CF, values: _CF, before: str, after: str) -> CurveCore: ...
    @staticmethod
    def linear(times: _CF, values: _CF, before: str, after: str) -> CurveCore: ...
    @staticmethod
    def natural(times: _CF, values: _CF, before: str, after: str) -> CurveCore: ...
    @staticmethod
    def hermite(
        times: _CF, values: _CF, in_tangents: _CF, out_tangents: _CF, before: str, after: str
    ) -> CurveCore: ...
    @staticmethod
    def catmull_rom(times: _CF, values: _CF, kind: str, before: str, after: str) -> CurveCore: ...
    @staticmethod
    def kochanek_bartels(times: _CF, values: _CF, tcb: _CF, before: str, after: str) -> CurveCore: ...
    @staticmethod
    def bezier(
        times: _CF,
        values: _CF,
        left_times: _CF,
        left_values: _CF,
        right_times: _CF,
        right_values: _CF,
        left_kinds: list[str],
        right_kinds: list[str],
        before: str,
        after: str,
    ) -> CurveCore: ...
    @property
    def dim(self) -> int: ...
    @property
    def domain(self) -> tuple[float, float]: ...
    def evaluate(self, t: _CF, nu: int, out: _CF) -> None: ...
    def tangents(self) -> tuple[_CF, _CF]: ...
    def handles(self) -> tuple[_CF, _CF, _CF, _CF]: ...
    def arc_length(self, breaks: _CF, tol: float) -> ArcLengthCore: ...

@_final
class ArcLengthCore:
    @property
    def length(self) -> float: ...
    @property
    def dim(self) -> int: ...
    @property
    def intervals(self) -> int: ...
    def evaluate(self, s: _CF, nu: int, out: _CF) -> None: ...
    def time_at(self, s: _CF, out: _CF) -> None: ...
    def arc_length_at(self, t: _CF, out: _CF) -> None: ...

def basis_matrix(name: str) -> list[list[float]]: ...
def basis_conversion(from_: str, to: str) -> list[list[float]]: ...

# --- scene.rs ------------------------------------------------------------------------------

from typing import final as _final_scene

_SF = npt.NDArray[np.float64]
_SI = npt.NDArray[np.int64]

@_final_scene
class SkeletonCore:
    @property
    def num_joints(self) -> int: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def parents(self) -> _SI: ...
    def rest_pose(self) -> tuple[_SF, _SF, _SF]: ...
    def find(self, name: str) -> int: ...
    def world(
        self,
        translations: _SF,
        rotations: _SF,
        scales: _SF,
        roots: _SF,
        out_matrices: _SF | None = None,
        out_positions: _SF | None = None,
    ) -> None: ...

@_final_scene
class ClipCore:
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def start(self) -> float: ...
    @property
    def num_joints(self) -> int: ...
    @property
    def num_morph_tracks(self) -> int: ...
    def animated(self, skeleton: SkeletonCore, channel: str) -> list[int]: ...
    def track(self, skeleton: SkeletonCore, joint: int, channel: str) -> tuple[str, _SF, _SF] | None: ...
    def sample(
        self,
        skeleton: SkeletonCore,
        times: _SF,
        out_translations: _SF,
        out_rotations: _SF,
        out_scales: _SF,
    ) -> None: ...
    def world(
        self,
        skeleton: SkeletonCore,
        times: _SF,
        roots: _SF,
        out_matrices: _SF | None = None,
        out_positions: _SF | None = None,
    ) -> None: ...

@_final_scene
class SkinCore:
    @property
    def name(self) -> str: ...
    @property
    def joints(self) -> _SI: ...
    def inverse_bind_matrices(self) -> _SF: ...
    def bind_pose(self) -> _SF: ...
    def skinning_matrices(self, skeleton: SkeletonCore, models: _SF, out: _SF) -> None: ...

def load_file(
    path: str, position_mode: str = "replace"
) -> tuple[
    SkeletonCore,
    list[ClipCore],
    list[SkinCore],
    list[str],
    str,
    float | None,
    list[str],
    MeshesCore | None,
]: ...
def save_file(
    path: str,
    skeleton: SkeletonCore,
    clips: list[ClipCore],
    skins: list[SkinCore],
    clip: int = 0,
    frame_time: float | None = None,
    source_frame_time: float | None = None,
    rotation_order: str | None = None,
    positions: str = "animated",
    embed: bool = False,
    overwrite: bool = False,
) -> list[str]: ...

# --- skin.rs -------------------------------------------------------------------------------

@_final_scene
class SurfaceCore:
    @property
    def node(self) -> int: ...
    @property
    def mesh(self) -> int: ...
    @property
    def primitive(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def skin(self) -> int | None: ...
    @property
    def num_vertices(self) -> int: ...
    @property
    def influences_per_vertex(self) -> int: ...
    @property
    def mode(self) -> str: ...
    @property
    def target_names(self) -> list[str]: ...
    def positions(self) -> _SF: ...
    def normals(self) -> _SF: ...
    def tangents(self) -> _SF: ...
    def triangles(self) -> _SI: ...
    def joints(self) -> _SI: ...
    def weights(self) -> _SF: ...
    def targets(self) -> list[list[_SF]]: ...
    def default_weights(self) -> _SF: ...
    def morph_weights(self, clip: ClipCore | None, times: _SF, out: _SF) -> None: ...
    def deform_times(
        self,
        skeleton: SkeletonCore,
        clip: ClipCore | None,
        times: _SF,
        method_name: str,
        out_positions: _SF,
        out_normals: _SF | None = None,
    ) -> None: ...
    def deform_poses(
        self,
        skeleton: SkeletonCore,
        translations: _SF,
        rotations: _SF,
        scales: _SF,
        morph_weights: _SF | None,
        method_name: str,
        out_positions: _SF,
        out_normals: _SF | None = None,
    ) -> None: ...

@_final_scene
class MeshesCore: ...

def surfaces_of(meshes: MeshesCore) -> list[SurfaceCore]: ...

# --- ik.rs -----------------------------------------------------------------------------------

_IKF = npt.NDArray[np.float64]

def ik_solve(
    skeleton: SkeletonCore,
    root: int,
    tip: int,
    limits: list[tuple[str, list[float], str]],
    references: _IKF | None,
    translations: _IKF,
    rotations: _IKF,
    scales: _IKF,
    roots: _IKF,
    positions: _IKF | None,
    target_rotations: _IKF | None,
    count: int,
    solver: str,
    offset: list[float],
    position_weight: float,
    rotation_weight: float,
    max_iterations: int | None,
    tolerance: float | None,
    rotation_tolerance: float | None,
    damping: float | None,
    weight: float,
    restarts: int | None,
    pole: list[float] | None,
    mid_axis: list[float] | None,
    twist: float | None,
    soften: float | None,
    forward: list[float] | None,
    up: list[float] | None,
    out_rotations: _IKF,
    out_reached: npt.NDArray[np.bool_],
    out_error: _IKF,
    out_rotation_error: _IKF,
    out_iterations: npt.NDArray[np.uint64],
    threads: int,
) -> None: ...
def skeleton_from_parents(
    names: list[str],
    parents: npt.NDArray[np.int64],
    translations: _IKF,
    rotations: _IKF,
    scales: _IKF,
) -> SkeletonCore: ...
def ik_bake(
    skeleton: SkeletonCore,
    clip: ClipCore,
    root: int,
    tip: int,
    limits: list[tuple[str, list[float], str]],
    references: _IKF | None,
    goal: str,
    plant: tuple[float, float],
    plant_position: list[float] | None,
    follow_times: _IKF | None,
    follow_targets: _IKF | None,
    frame_rate: float,
    weight: float,
    fade: float,
    solver: str,
    max_iterations: int | None,
    tolerance: float | None,
    rotation_tolerance: float | None,
    damping: float | None,
    restarts: int | None,
    pole: list[float] | None,
    mid_axis: list[float] | None,
    twist: float | None,
    soften: float | None,
    root_matrix: list[float],
    name: str,
) -> tuple[
    ClipCore,
    _IKF,
    npt.NDArray[np.bool_],
    npt.NDArray[np.bool_],
    _IKF,
    npt.NDArray[np.uint64],
]: ...

# --- cli.rs ----------------------------------------------------------------------------------

def _cli_main(argv: list[str]) -> int: ...

# --- plot.rs ---------------------------------------------------------------------------------

# (y_label, line names, values (L, N), key indices per line, tangent handles (T, 2, 2) per line)
_PanelParts = tuple[str, list[str], _F64, list[npt.NDArray[np.int64]], list[_F64]]
# (title, x_label, x_name, xs (N,), panels)
_ChartParts = tuple[str, str, str, _F64, list[_PanelParts]]

def joint_series(
    skeleton: SkeletonCore,
    clip: ClipCore,
    joints: list[int],
    what: str,
    space: str = "local",
    seq: str = "XYZ",
    fps: float = 240.0,
) -> _ChartParts: ...
def compare_series(methods: list[str], keys: _F64, samples: int = 200) -> _ChartParts: ...
def render_frame(
    skeleton: SkeletonCore,
    clip: ClipCore | None,
    skins: list[SkinCore],
    meshes: MeshesCore | None,
    time: float,
    width: int,
    height: int,
    camera: str = "front",
    show: str | None = None,
    background: tuple[int, int, int] | None = None,
    skin: str = "lbs",
) -> npt.NDArray[np.uint8]: ...
