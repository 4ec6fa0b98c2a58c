"""Mode selection: the behaviour tree of the paper's Fig. 2, as an explicit selector.

Read top to bottom, first match wins:

1. no usable hand estimate            -> PROTECTIVE_STOP (safe stop, never motion)
2. free drive latched, d_FD <= d_DCT  -> FREE_DRIVE  (hysteresis: leave only above d_DCT)
3. d_FD <= d_ACT                      -> FREE_DRIVE  (latch)
4. d_RO <= d_AT                       -> AVOID_TYPE1 if angle(v_R, n_RO) < theta_OBS
                                         else AVOID_TYPE2
5. otherwise                          -> POSITION

d_FD is the distance the free-drive thresholds are compared with: d_RO as printed, or the
surface gap between the robot's bodies and the hand (``free_drive_distance``, I27); the
avoidance zone d_AT always reads d_RO. At the exact thresholds the more protective branch
is taken (docs/interpretation.md).
An optional hysteresis band h on the type test (``type_hysteresis_deg``; 0 is the paper)
keeps a type-1 obstacle type 1 until the angle exceeds theta_OBS + h, and a type-2 one
type 2 until it falls below theta_OBS - h; on entering the zone the plain test applies.
"""

from __future__ import annotations

import math
from enum import StrEnum


class Mode(StrEnum):
    """Controller mode, as written in the ``mode`` column of traces."""

    POSITION = "position"
    AVOID_TYPE1 = "avoid_type1"
    AVOID_TYPE2 = "avoid_type2"
    FREE_DRIVE = "free_drive"
    PROTECTIVE_STOP = "protective_stop"
    SSM_SLOW = "ssm_slow"
    GOAL_BLOCKED = "goal_blocked"


class ModeSelector:
    """Stateful selector: it only remembers whether free drive is latched."""

    __slots__ = (
        "_cos_enter",
        "_cos_leave",
        "_cos_theta",
        "_d_act",
        "_d_at",
        "_d_dct",
        "free_drive_latched",
        "last_avoid",
    )

    def __init__(
        self,
        d_at_m: float,
        d_act_m: float,
        d_dct_m: float,
        theta_obs_deg: float,
        hysteresis_deg: float = 0.0,
    ):
        if not (0.0 < d_act_m < d_dct_m) or not (d_act_m < d_at_m):
            raise ValueError("need 0 < d_act < d_dct and d_act < d_at")
        if not 0.0 < theta_obs_deg < 180.0:
            raise ValueError("theta_obs_deg must lie in (0, 180)")
        self._d_at = d_at_m
        self._d_act = d_act_m
        self._d_dct = d_dct_m
        if not 0.0 <= hysteresis_deg < min(theta_obs_deg, 180.0 - theta_obs_deg):
            raise ValueError("hysteresis_deg must lie in [0, min(theta, 180 - theta))")
        self._cos_theta = math.cos(math.radians(theta_obs_deg))
        self._cos_leave = math.cos(math.radians(theta_obs_deg + hysteresis_deg))
        self._cos_enter = math.cos(math.radians(theta_obs_deg - hysteresis_deg))
        self.free_drive_latched = False
        self.last_avoid: Mode | None = None

    def reset(self) -> None:
        self.free_drive_latched = False
        self.last_avoid = None

    def select(self, d_ro_m: float | None, cos_angle: float, d_free_m: float | None = None) -> Mode:
        """Pick the mode from d_RO (None: no usable hand estimate) and cos(angle(v_R, n_RO)).

        The obstacle is type 1 (imminent) when the angle is below theta_OBS, that is when
        cos(angle) > cos(theta_OBS). ``d_free_m`` (m), when given, is compared with d_ACT
        and d_DCT in place of d_RO (the surface gap of I27).
        """
        mode = self._select(d_ro_m, cos_angle, d_ro_m if d_free_m is None else d_free_m)
        self.last_avoid = mode if mode in (Mode.AVOID_TYPE1, Mode.AVOID_TYPE2) else None
        return mode

    def _select(self, d_ro_m: float | None, cos_angle: float, d_fd_m: float | None) -> Mode:
        if d_ro_m is None or d_fd_m is None:
            return Mode.PROTECTIVE_STOP
        if self.free_drive_latched:
            if d_fd_m <= self._d_dct:
                return Mode.FREE_DRIVE
            self.free_drive_latched = False
        if d_fd_m <= self._d_act:
            self.free_drive_latched = True
            return Mode.FREE_DRIVE
        if d_ro_m <= self._d_at:
            if self.last_avoid is Mode.AVOID_TYPE1:
                threshold = self._cos_leave
            elif self.last_avoid is Mode.AVOID_TYPE2:
                threshold = self._cos_enter
            else:
                threshold = self._cos_theta
            return Mode.AVOID_TYPE1 if cos_angle > threshold else Mode.AVOID_TYPE2
        return Mode.POSITION
