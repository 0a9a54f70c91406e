"""Natural vibration of coupled Euler-Bernoulli beams by the transfer matrix method of linear
multibody systems (MSTMM). Type stubs of the extension module built from crates/mstmm-py;
see docs/python.md."""

import os
from typing import Any, Dict, List, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]
PathLike = Union[str, "os.PathLike[str]"]

class MstmmError(Exception):
    """Base class of the errors of mstmm."""

class ModelError(MstmmError):
    """A malformed or invalid model; the message names the file (if any) and the item."""

class SolveError(MstmmError):
    """A failed solve (incomplete count, too few roots below the limit, ...)."""

class SweepError(MstmmError):
    """A malformed sweep (file, parameter, pointer, step) or a failed step."""

class Check(TypedDict):
    part: int
    counted: int
    found: int
    complete: bool
    omega_sq_left: float
    omega_sq_right: float
    omega_sq_height: float
    omega_limit: float
    worst_rounding: float

class BeamShape(TypedDict):
    x: FloatArray
    Y: FloatArray
    Theta: FloatArray
    M: FloatArray
    Q: FloatArray

class ModeShape(TypedDict):
    index: int
    omega: float
    residual: float
    modal_mass: float
    beams: Dict[str, BeamShape]

class Model:
    """A validated model (format v1): beams of property segments, springs, point elements."""

    @staticmethod
    def from_json(path: PathLike) -> "Model":
        """Reads a model file; raises ModelError (naming file and item) or OSError."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Model":
        """Validates a model given as plain data (what json.load of a model file gives)."""
    def to_dict(self) -> Dict[str, Any]:
        """The model as plain data; from_dict reads it back to the same model."""
    @property
    def name(self) -> str: ...
    @property
    def beams(self) -> List[str]:
        """Beam names, in file order."""
    @property
    def springs(self) -> List[str]:
        """Names of the springs between two beams, in file order."""
    @property
    def path(self) -> Optional[str]:
        """The file the model was read from, or None."""
    def solve(
        self,
        modes: Optional[int] = None,
        omega_max: Optional[float] = None,
        *,
        omega_limit: Optional[float] = None,
        reference: str = "cg",
        numbering: str = "names",
    ) -> "Spectrum":
        """The lowest `modes` (default 10) natural frequencies, or all up to `omega_max`
        rad/s, with the completeness check. The GIL is released while solving."""

class Spectrum:
    """Natural modes, ascending, with the argument-principle check of every part."""

    def __len__(self) -> int: ...
    @property
    def omega(self) -> FloatArray: ...
    @property
    def hz(self) -> FloatArray: ...
    @property
    def omega_sq_re(self) -> FloatArray: ...
    @property
    def omega_sq_im(self) -> FloatArray: ...
    @property
    def omega_error(self) -> FloatArray: ...
    @property
    def rigid_body(self) -> BoolArray: ...
    @property
    def stable(self) -> BoolArray: ...
    @property
    def stability(self) -> npt.NDArray[np.str_]:
        """"stable", "divergence" or "flutter" per mode."""
    @property
    def multiplicity(self) -> IntArray: ...
    @property
    def copy(self) -> IntArray: ...
    @property
    def part(self) -> IntArray: ...
    @property
    def index(self) -> IntArray: ...
    @property
    def checks(self) -> List[Check]: ...
    @property
    def complete(self) -> bool: ...
    @property
    def real_evaluations(self) -> int: ...
    @property
    def complex_evaluations(self) -> int: ...
    @property
    def generalized_mass(self) -> FloatArray: ...
    @property
    def generalized_stiffness(self) -> FloatArray: ...
    @property
    def participation_translation(self) -> FloatArray: ...
    @property
    def participation_rotation(self) -> FloatArray: ...
    @property
    def effective_mass_translation(self) -> FloatArray: ...
    @property
    def effective_mass_rotation(self) -> FloatArray: ...
    @property
    def cumulative_translation(self) -> FloatArray: ...
    @property
    def cumulative_rotation(self) -> FloatArray: ...
    @property
    def modal(self) -> List[Optional[Dict[str, Any]]]:
        """Every modal quantity per mode (None for an unstable mode)."""
    @property
    def modal_reference(self) -> Dict[str, Any]: ...
    def to_dict(self, modal: bool = True) -> Dict[str, Any]:
        """The `mstmm solve --json` document."""
    def mode_shapes(self, points: int = 201) -> List[Optional[ModeShape]]:
        """Mass-normalised shapes of every mode (None for an unstable mode)."""
    def mode_shape(self, index: int, points: int = 201) -> Optional[ModeShape]:
        """The shape of mode `index` (1-based)."""

def run_sweep(
    sweep: Union[PathLike, Dict[str, Any]],
    out: Optional[PathLike] = None,
    *,
    threads: Optional[int] = None,
    resume: bool = False,
    shard: Optional[Tuple[int, int]] = None,
) -> Optional[Dict[str, Any]]:
    """Runs a sweep (docs/sweeps.md); returns the sweep.json document (None for a shard)."""

def merge_sweep(out: PathLike, shards: List[PathLike]) -> Optional[Dict[str, Any]]:
    """Joins shard folders into `out` and writes the outputs; returns the sweep.json document."""
