"""The experiment schema: every key of an experiment TOML, as frozen pydantic models that
forbid unknown keys. Units are in the names or the field descriptions; positions are in
UR's base frame (m). Loading and overrides: ``config/loading.py``.
"""

from __future__ import annotations

from typing import Literal

import tomli_w
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from cobotgear_cli.config.faults import FaultsConfig
from cobotgear_cli.config.human_body import (
    BODY_POINTS,
    MocapConfig,
    WholeArmConfig,
    check_tracked_points,
)
from cobotgear_cli.config.tracker import TrackerConfig
from cobotgear_cli.config.vectors import Vec3, finite_vec, hand_vec
from cobotgear_cli.controller.params import ControllerParams
from cobotgear_cli.controller.registry import check_name


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ExperimentMeta(_Model):
    """Name and default seed of an experiment."""

    name: str
    description: str = ""
    seed: int = Field(0, ge=0, le=2**32 - 1)
    checks: Literal["", "geometry"] = Field(
        "",
        description="'geometry': also simulate every run without the human and write the "
        "geometry suite's pass/fail table (analysis/geometry.py)",
    )


class TaskConfig(_Model):
    """The TCP's task in the base frame (m): from ``start`` to ``goal`` (point-to-point), or
    around ``waypoints`` for ``laps`` laps, returning to the first (the triangle task)."""

    kind: str = Field("point_to_point", pattern="^(point_to_point|triangle|pick_and_place)$")
    start: Vec3 = (-0.3, 0.8, 0.7)
    goal: Vec3 = (0.3, 0.8, 0.7)
    waypoints: tuple[Vec3, ...] = ()
    laps: int = Field(1, ge=1, le=1000)
    goal_tolerance_m: float = Field(0.01, gt=0.0, le=0.2)
    settle_tolerance_m: float = Field(0.002, gt=0.0, le=0.2)
    timeout_s: float = Field(30.0, gt=0.0, le=3600.0)
    stall_time_s: float = Field(
        8.0,
        gt=0.0,
        le=3600.0,
        description="a run whose distance to its current goal has not shrunk by "
        "stall_progress_m for this long ends as stalled, s",
    )
    stall_progress_m: float = Field(0.01, gt=0.0, le=1.0)

    _v = field_validator("start", "goal")(finite_vec)

    @field_validator("waypoints")
    @classmethod
    def _wps(cls, v: tuple[Vec3, ...]) -> tuple[Vec3, ...]:
        for w in v:
            finite_vec(w)
        if v and len(v) < 2:
            raise ValueError("give at least two waypoints")
        return v

    def goals(self) -> list[Vec3]:
        """The sequence of goals the TCP visits, in order."""
        if not self.waypoints:
            return [self.goal]
        lap = [*self.waypoints[1:], self.waypoints[0]]
        return lap * self.laps


class RobotConfig(_Model):
    """The UR10 and where it stands."""

    tool_offset: Vec3 = Field((0.0, 0.0, 0.0), description="TCP offset from tool0, flange frame, m")
    tool_radius_m: float = Field(
        0.0175,
        gt=0.0,
        le=0.2,
        description="radius of the tool's collision cylinder (from tool0 to the TCP), m; "
        "default: a suction tool 3.5 cm across",
    )
    pedestal_height_m: float = Field(0.8, ge=0.0, le=3.0)
    joint_accel_radps2: float = Field(
        1.4,
        gt=0.0,
        le=40.0,
        description="speedj acceleration of the leading joint, rad/s^2 (URScript movej "
        "default a = 1.4)",
    )

    _v = field_validator("tool_offset")(finite_vec)


class SimConfig(_Model):
    """Simulation rates (PyBullet DIRECT)."""

    physics_hz: float = Field(240.0, ge=60.0, le=2000.0)
    control_period_s: float = Field(0.1, gt=0.0, le=1.0, description="paper: T = 100 ms")
    trace_period_s: float = Field(0.05, gt=0.0, le=1.0)
    free_drive_mass_kg: float = Field(
        8.0, gt=0.0, le=1000.0, description="free-drive admittance: virtual TCP mass, kg"
    )
    free_drive_damping_nspm: float = Field(
        100.0, gt=0.0, le=1e5, description="free-drive admittance: virtual TCP damping, N s/m"
    )
    render_fps: float = Field(
        0.0, ge=0.0, le=30.0, description="animation frames per simulated second (0: none)"
    )
    contact_check_margin_m: float = Field(
        0.05,
        ge=0.0,
        le=1.0,
        description="hand-robot contacts are queried every physics step while the last "
        "clearance sample is below this (exact for relative speeds < margin / trace period)",
    )

    @model_validator(mode="after")
    def _rates(self) -> SimConfig:
        dt = 1.0 / self.physics_hz
        for name in ("control_period_s", "trace_period_s"):
            value = getattr(self, name)
            if value < dt - 1e-12:
                raise ValueError(f"{name} ({value} s) is shorter than one physics step ({dt} s)")
        return self

    @property
    def steps_per_tick(self) -> int:
        return max(1, round(self.control_period_s * self.physics_hz))

    @property
    def steps_per_trace(self) -> int:
        return max(1, round(self.trace_period_s * self.physics_hz))


class Placement(_Model):
    """A named hand placement (centre, base frame, m); ``start`` and ``goal`` (m), when
    given, replace the task's for this placement (the geometry suite's cases)."""

    name: str = Field(pattern=r"^[A-Za-z0-9_\-]+$")
    position: Vec3
    figure: str = ""
    start: Vec3 | None = None
    goal: Vec3 | None = None

    _v = field_validator("position")(hand_vec)

    @field_validator("start", "goal")
    @classmethod
    def _finite(cls, v: Vec3 | None) -> Vec3 | None:
        return None if v is None else finite_vec(v)


class Reach(_Model):
    """One scripted reach: from rest to ``target`` in ``duration_s``, dwell, and back."""

    start_s: float = Field(ge=0.0, le=3600.0)
    target: Vec3
    duration_s: float = Field(gt=0.05, le=30.0)
    dwell_s: float = Field(0.0, ge=0.0, le=600.0)

    _v = field_validator("target")(hand_vec)


class RandomReaches(_Model):
    """Reaches to uniform targets in a box, Poisson-spaced in time (from the run seed)."""

    box_min: Vec3 = (-0.3, 0.6, 0.5)
    box_max: Vec3 = (0.3, 0.9, 0.8)
    mean_interval_s: float = Field(3.0, gt=0.0, le=600.0)
    duration_min_s: float = Field(0.6, gt=0.05, le=30.0)
    duration_max_s: float = Field(1.2, gt=0.05, le=30.0)
    dwell_min_s: float = Field(0.5, ge=0.0, le=600.0)
    dwell_max_s: float = Field(2.0, ge=0.0, le=600.0)
    horizon_s: float = Field(120.0, gt=0.0, le=3600.0)

    _v = field_validator("box_min", "box_max")(hand_vec)


class HumanConfig(_Model):
    """The human: a hand sphere and a forearm capsule (``body = "whole_arm"`` adds the
    upper arm, head and torso), how it moves, and which of its points are tracked."""

    radius_m: float = Field(0.04, gt=0.0, le=0.3)
    position: Vec3 | None = Field(None, description="a single placement, scenario 'custom'")
    placements: tuple[Placement, ...] = ()
    motion: str = Field("static", pattern="^(static|reaches|random|replay|task|mocap)$")
    body: str = Field("hand_forearm", pattern="^(" + "|".join(BODY_POINTS) + ")$")
    tracked_points: tuple[str, ...] = Field(
        ("hand",), description="points with a tracker each; the paper tracks the hand only"
    )
    whole_arm: WholeArmConfig = WholeArmConfig()
    mocap: MocapConfig = MocapConfig()
    rest: Vec3 = Field((0.0, 1.25, 0.6), description="hand position between reaches, m")
    reaches: tuple[Reach, ...] = ()
    random: RandomReaches = RandomReaches()
    replay_csv: str | None = None
    replay_max_mb: float = Field(
        50.0, gt=0.0, le=10000.0, description="size limit of the replay file, MB"
    )
    max_speed_mps: float = Field(1.6, gt=0.0, le=10.0, description="peak hand speed allowed")
    forearm: bool = True
    forearm_radius_m: float = Field(0.035, gt=0.0, le=0.3)
    elbow_offset: Vec3 = Field((0.0, 0.25, -0.1), description="elbow minus hand, m")
    push_stiffness_npm: float = Field(
        400.0, ge=0.0, le=1e5, description="free-drive push spring, N/m (sim/push.py)"
    )
    push_range_m: float = Field(
        0.08, ge=0.0, le=1.0, description="the push acts while hand centre to TCP < this, m"
    )
    push_max_n: float = Field(40.0, ge=0.0, le=1000.0, description="push force cap, N")

    @field_validator("position", "rest")
    @classmethod
    def _in_workspace(cls, v: Vec3 | None) -> Vec3 | None:
        return None if v is None else hand_vec(v)

    @model_validator(mode="after")
    def _some(self) -> HumanConfig:
        if self.position is not None and self.motion != "static":
            # the summary would report a hand never simulated
            raise ValueError(
                f"human.position is ignored by human.motion = '{self.motion}' (only "
                "'static' places the hand there); drop human.position or set "
                "human.motion = 'static'"
            )
        if self.motion == "static" and self.position is None and not self.placements:
            raise ValueError("give human.position or at least one [[human.placements]]")
        if self.motion == "reaches" and not self.reaches:
            raise ValueError("human.motion = 'reaches' needs [[human.reaches]]")
        if self.motion == "replay" and not self.replay_csv:
            raise ValueError("human.motion = 'replay' needs human.replay_csv")
        names = [p.name for p in self.placements]
        if len(set(names)) != len(names):
            raise ValueError("human.placements names must be unique")
        self._check_tracked()
        return self

    def _check_tracked(self) -> None:
        check_tracked_points(self.tracked_points, self.body, self.forearm)

    def scenarios(self) -> tuple[Placement, ...]:
        if self.position is not None:
            return (Placement(name="custom", position=self.position),)
        if self.placements:
            return self.placements
        return (Placement(name=self.motion, position=self.rest),)


class SweepSpec(_Model):
    """Default values of a sweep parameter."""

    values: tuple[float, ...]


class SweepsConfig(_Model):
    theta_obs: SweepSpec = SweepSpec(values=(35.0, 40.0, 45.0, 50.0))
    d_at: SweepSpec = SweepSpec(values=(0.1, 0.2, 0.3))


class SceneObject(_Model):
    """An object on the rack: a 5 cm cube or cylinder owned by the robot or the human."""

    name: str = Field(pattern=r"^[A-Za-z0-9_\-]+$")
    shape: str = Field(pattern="^(cube|cylinder)$")
    owner: str = Field(pattern="^(robot|human)$")
    position: Vec3
    colour: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)

    _v = field_validator("position")(finite_vec)


class SceneConfig(_Model):
    """The pick-and-place scene: a rack, one box per side, the objects (base frame, m)."""

    rack_center: Vec3 = (0.0, 0.85, 0.25)
    rack_half_extents: Vec3 = (0.45, 0.1, 0.05)
    robot_box: Vec3 = Field((-0.55, 0.45, 0.05), description="centre of the box floor")
    human_box: Vec3 = Field((0.45, 1.2, 0.05), description="centre of the box floor")
    box_half_size_m: float = Field(0.1, gt=0.02, le=0.5)
    box_wall_height_m: float = Field(0.06, gt=0.0, le=0.5)
    object_half_size_m: float = Field(0.025, gt=0.005, le=0.1)
    object_mass_kg: float = Field(0.1, gt=0.0, le=5.0)
    approach_height_m: float = Field(0.12, gt=0.02, le=0.5)
    suction_range_m: float = Field(0.015, gt=0.0, le=0.1)
    human_start_s: float = Field(2.0, ge=0.0, le=600.0)
    human_reach_s: float = Field(0.9, gt=0.1, le=10.0)
    human_grasp_s: float = Field(0.4, ge=0.0, le=10.0)
    objects: tuple[SceneObject, ...] = ()


class ExperimentConfig(_Model):
    """A whole experiment file."""

    experiment: ExperimentMeta
    task: TaskConfig = TaskConfig()
    controller: ControllerParams = ControllerParams()
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    human: HumanConfig
    tracker: TrackerConfig = TrackerConfig()
    scene: SceneConfig = SceneConfig()
    faults: FaultsConfig = FaultsConfig()
    sweeps: SweepsConfig = SweepsConfig()

    @model_validator(mode="after")
    def _known_controller(self) -> ExperimentConfig:
        check_name(self.controller.kind)  # the registry is the one list of names
        return self

    def to_toml(self) -> str:
        return tomli_w.dumps(self.model_dump(mode="json", exclude_none=True))


#: Sweep parameter name on the CLI -> dotted config key.
SWEEP_KEYS = {"theta_obs": "controller.theta_obs_deg", "d_at": "controller.d_at"}
