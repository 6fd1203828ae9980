"""funcvol: time-varying scattered volume data as sums of ellipsoidal Gaussians."""
from typing import Any, Callable, Iterable, Optional, Sequence as Seq, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class Sequence:
    """An encoded series, read from an .fvol file."""

    def __len__(self) -> int: ...
    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    @property
    def info(self) -> dict[str, Any]: ...
    @property
    def frames(self) -> list[dict[str, Any]]: ...
    def eval(self, points: npt.ArrayLike, *, step: Optional[int] = None,
             time: Optional[float] = None) -> npt.NDArray[np.float64]: ...
    def eval_grid(self, step: Optional[int] = None, dims: Optional[Tuple[int, int, int]] = None,
                  origin: Optional[Tuple[float, float, float]] = None,
                  spacing: Optional[Tuple[float, float, float]] = None, *,
                  time: Optional[float] = None) -> npt.NDArray[np.float64]: ...
    def grid(self, dims: Optional[Tuple[int, int, int]] = None) -> dict[str, Any]: ...
    def functions(self, step: int) -> np.ndarray: ...

def open(path: str) -> Sequence: ...
def encode(points: npt.ArrayLike, values: Iterable[npt.ArrayLike], path: str, *,
           error: Optional[float] = None, abs: Optional[float] = None,
           normalize: str = "range", temporal: str = "de",
           modes: Optional[str] = None, gof: int = 16, times: Optional[Seq[float]] = None,
           steps: Optional[int] = None, overwrite: bool = False, field: str = "",
           threads: Optional[int] = None,
           progress: Optional[Callable[[int, int], Any]] = None,
           alpha: float = ..., norm: str = ..., pframe_norm: str = ..., basis: str = ...,
           max_functions: int = ..., coarse_to_fine: int = ..., format_version: int = ...,
           quant_budget: float = ..., axis_scale: Tuple[float, float, float] = ...,
           min_points_per_function: float = ..., code_economy: bool = ...,
           smooth_iframes: bool = ...) -> Sequence: ...
def verify(sequence: Sequence, points: npt.ArrayLike,
           values: Iterable[npt.ArrayLike]) -> list[Tuple[float, float]]: ...
