"""Type stubs of the compiled module (crates/quadsmc-py/src/, registered in lib.rs).
`make test` checks them against the module with mypy's stubtest."""

from typing import Any, Mapping

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base, final

from .types import Gains, Params, Reference

__all__ = [
    "_simulate", "_rust_run_seconds", "_compare", "_montecarlo", "_csv_rows", "_summary_table", "_builtin_scenario",
    "_max_threads", "scenarios", "metrics",
    "paper_params", "plant_derivative", "rigid_body_derivative", "reference", "euler_state",
    "StepController", "Setpoint", "BatchStatistics", "MAX_ROWS_IN_MEMORY",
]

MAX_ROWS_IN_MEMORY: int

def _simulate(source: str, is_json: bool, controller: str | None = ..., duration: float | None = ...) -> dict[str, Any]: ...
def _rust_run_seconds(source: str, is_json: bool, controller: str | None = ...) -> float: ...
def _compare(source: str, is_json: bool) -> str: ...
def _montecarlo(
    source: str,
    is_json: bool,
    runs: int,
    controller: str | None = ...,
    vary: str = ...,
    seed: int | None = ...,
    threads: int | None = ...,
    duration: float | None = ...,
    first: int = ...,
) -> dict[str, Any]: ...
def _csv_rows(columns: Mapping[str, Any], header: bool) -> str: ...
def _summary_table(summary: Mapping[str, Any]) -> str: ...
def _builtin_scenario(name: str) -> str | None: ...
def _max_threads() -> int: ...
def scenarios() -> list[str]: ...
def metrics() -> list[dict[str, Any]]: ...
def paper_params() -> Params: ...
def plant_derivative(
    state: npt.ArrayLike,
    inputs: npt.ArrayLike,
    omega_r: float | None = ...,
    disturbance: npt.ArrayLike | None = ...,
    params: Params | Mapping[str, float] | None = ...,
) -> npt.NDArray[np.float64]: ...
def rigid_body_derivative(
    state: npt.ArrayLike,
    commanded: npt.ArrayLike,
    disturbance: npt.ArrayLike | None = ...,
    params: Params | Mapping[str, float] | None = ...,
    frame: str | None = ...,
    tau_up: float | None = ...,
    tau_down: float | None = ...,
) -> npt.NDArray[np.float64]: ...
def reference(t: float, scenario: str | None = ...) -> Reference: ...
def euler_state(state: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

@final
class BatchStatistics:
    def __new__(
        cls,
        source: str,
        is_json: bool,
        runs: int,
        controller: str | None = ...,
        vary: str = ...,
        seed: int | None = ...,
        duration: float | None = ...,
    ) -> BatchStatistics: ...
    def add(self, columns: Mapping[str, Any]) -> None: ...
    def distribution(self) -> dict[str, Any]: ...

@final
class Setpoint:
    @property
    def thrust(self) -> float: ...
    @property
    def attitude(self) -> npt.NDArray[np.float64]: ...
    @property
    def yaw_rate(self) -> float: ...
    @property
    def invalid_input(self) -> bool: ...

@disjoint_base
class StepController:
    def __new__(
        cls,
        kind: str,
        params: Params | Mapping[str, float] | None = ...,
        gains: Gains | Mapping[str, Any] | None = ...,
        mode: str | None = ...,
        scenario: str | None = ...,
        is_json: bool = ...,
    ) -> StepController: ...
    def step(
        self, state: npt.ArrayLike, reference: Reference | Mapping[str, Any], dt: float, body_rates: bool | None = ...
    ) -> dict[str, Any]: ...
    def position_step(
        self, state: npt.ArrayLike, reference: Reference | Mapping[str, Any], dt: float, body_rates: bool | None = ...
    ) -> Setpoint: ...
    def attitude_step(
        self, state: npt.ArrayLike, setpoint: Setpoint, dt: float, body_rates: bool | None = ...
    ) -> dict[str, Any]: ...
    def set_actuator_saturation(
        self, torque: tuple[bool, bool, bool] | None = ..., thrust: bool | None = ...
    ) -> None: ...
    def reset(self) -> None: ...
    @property
    def estimate_names(self) -> list[str]: ...
