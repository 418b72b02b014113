"""The shapes of quadsmc's dict arguments, for type checkers and readers.

``Params`` uses the scenario's ``[vehicle]`` names, the one naming scheme
of every function that takes vehicle parameters. Every key is optional: a
missing one keeps the paper's value (Table 3, ``quadsmc.paper_params()``).
"""

from __future__ import annotations

from typing import Sequence, TypedDict


class Params(TypedDict, total=False):
    """Vehicle parameters (SI units), as in a scenario's ``[vehicle]``."""

    mass: float
    arm_length: float
    ix: float
    iy: float
    iz: float
    jr: float
    k_phi: float
    k_theta: float
    k_psi: float
    k_x: float
    k_y: float
    k_z: float
    g: float
    thrust_factor: float
    drag_factor: float
    omega_min: float
    omega_max: float


class Preset(TypedDict):
    """A vehicle preset (``quadsmc.preset_params``): its parameters, its
    frame (``"plus"`` or ``"x"``) and its motors' time constants (s;
    ``None`` for ideal rotors)."""

    params: Params
    frame: str
    tau_up: float | None
    tau_down: float | None


class Gains(TypedDict, total=False):
    """A controller's tuning, in the core's names: PC's gains (the
    scenario's ``[controller.pc]``), its estimate boxes
    (``[controller.bounds]``), BSMC's switching gains
    (``[controller.bsmc]``), SE3's gains (``[controller.se3]``), PX4's
    parameters (``[controller.px4]``, by PX4's lower-case names) and the
    command filter's ``filter_omega`` (``[controller]``); the paper's (for
    SE3 RotorPy's, for PX4 PX4's) value for a missing key. SBC's, BSMC's
    and ASMC's own gains follow from PC's by the matching rule."""

    c_att: Sequence[float]
    c_pos: Sequence[float]
    lambda_att: Sequence[float]
    lambda_pos: Sequence[float]
    gamma: Sequence[float]
    beta: Sequence[float]
    eta: Sequence[float]
    param_rel: float
    d4_ratio: Sequence[float]
    delta_att_max: Sequence[float]
    delta_pos_max: float
    a_pos_max: float
    mu_max: float
    k_s_att: Sequence[float]
    k_s_pos: Sequence[float]
    kp_pos: Sequence[float]
    kd_pos: Sequence[float]
    k_r: Sequence[float]
    k_omega: Sequence[float]
    k_ff: float
    filter_omega: float
    # PX4's parameters (``[controller.px4]``, quadsmc.Px4), in PX4's units.
    mpc_xy_p: float
    mpc_z_p: float
    mpc_xy_vel_p_acc: float
    mpc_xy_vel_i_acc: float
    mpc_xy_vel_d_acc: float
    mpc_z_vel_p_acc: float
    mpc_z_vel_i_acc: float
    mpc_z_vel_d_acc: float
    mpc_xy_vel_max: float
    mpc_z_vel_max_up: float
    mpc_z_vel_max_dn: float
    mpc_veld_lp: float
    mpc_tiltmax_air: float
    mpc_thr_min: float
    mpc_thr_max: float
    mpc_thr_xy_marg: float
    mc_roll_p: float
    mc_pitch_p: float
    mc_yaw_p: float
    mc_yaw_weight: float
    mc_rollrate_max: float
    mc_pitchrate_max: float
    mc_yawrate_max: float
    mc_rollrate_p: float
    mc_rollrate_i: float
    mc_rollrate_d: float
    mc_rollrate_ff: float
    mc_rr_int_lim: float
    mc_pitchrate_p: float
    mc_pitchrate_i: float
    mc_pitchrate_d: float
    mc_pitchrate_ff: float
    mc_pr_int_lim: float
    mc_yawrate_p: float
    mc_yawrate_i: float
    mc_yawrate_d: float
    mc_yawrate_ff: float
    mc_yr_int_lim: float
    imu_dgyro_cutoff: float


class Reference(TypedDict, total=False):
    """A reference for ``step`` and ``position_step`` (``quadsmc.reference(t)``
    gives one); ``pos``, ``vel`` and ``acc`` are required, ``jerk`` and
    ``snap`` (a geometric controller's feedforward) and the yaw terms are
    zero when left out."""

    pos: Sequence[float]
    vel: Sequence[float]
    acc: Sequence[float]
    jerk: Sequence[float]
    snap: Sequence[float]
    yaw: float
    yaw_rate: float
    yaw_acc: float
