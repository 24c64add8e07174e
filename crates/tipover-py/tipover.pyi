"""tipover: rollover stability of agricultural tractors on slopes.

Python bindings of the tipover Rust library. Angles enter and leave in
degrees (as in the CLI and the vehicle files), lengths in metres, masses in
kilograms, speeds in m/s, indices in percent. The numbers are those of the
``tipover`` CLI: the same library functions compute them.

Heavy calls release the GIL and run in parallel over the batch, writing
into numpy arrays that numpy allocated (a MemoryError when memory runs
out). A value out of its limits is a ValueError naming the argument; a
value of the wrong type (a complex number, None, a string) is a TypeError.

Code arrays (``numpy.int8``) index these tuples; -1 means "none" or a
failed point:

- ``EDGE_NAMES``: 0 left, 1 right, 2 front, 3 rear
- ``SUPPORT_NAMES``: 0 rigid, 1 axle-free, 2 axle-at-stop-left, 3 axle-at-stop-right
- ``PART_NAMES``: 0 whole, 1 rear-half, 2 front-half
- ``OUTCOME_NAMES``: 0 tip, 1 rolls-away, 2 held-by-friction, 3 stable
- ``FIRST_NAMES``: 0 none, 1 slide, 2 overturn, 3 rolls-away
- ``TYRE_NAMES``: 0 rl, 1 rr, 2 fl, 3 fr
- ``LEVEL_NAMES``: 0 safe, 1 caution, 2 danger
- ``REASON_NAMES``, ``FAULT_NAMES``, ``DEGRADED_NAMES``: the monitor's
  reasons, faults and degradations (``Monitor.run``)
"""

from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

EDGE_NAMES: tuple[str, str, str, str]
SUPPORT_NAMES: tuple[str, str, str, str]
PART_NAMES: tuple[str, str, str]
OUTCOME_NAMES: tuple[str, str, str, str]
FIRST_NAMES: tuple[str, str, str, str]
TYRE_NAMES: tuple[str, str, str, str]
LEVEL_NAMES: tuple[str, str, str]
REASON_NAMES: tuple[str, ...]
FAULT_NAMES: tuple[str, ...]
DEGRADED_NAMES: tuple[str, str]
MAX_HEADINGS: int
"""Most headings of one stability map on the statics core (3600)."""
MAX_POINTS: int
"""Most points of one circle study of a rigid vehicle (10 000 000)."""
MAX_CORE_POINTS: int
"""Most points of one circle study on the statics core (jointed or sprung
vehicle, or ``loads=True``): 200 000."""

ArrayLike = Union[float, Sequence[float], npt.NDArray[np.float64]]

class VehicleError(ValueError):
    """A vehicle file or dictionary that is not a valid vehicle; the message
    names the field (and, for text, the line)."""

class Vehicle:
    """A checked vehicle, as read from a vehicle file (TOML; the fields are
    documented in vehicles/README.md)."""

    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> "Vehicle":
        """Read a vehicle file (at most 1 MiB). Raises VehicleError."""
    @staticmethod
    def from_toml(text: str) -> "Vehicle":
        """A vehicle from the text of a vehicle file. Raises VehicleError."""
    @staticmethod
    def from_dict(d: dict[str, Any]) -> "Vehicle":
        """A vehicle from a dictionary with the fields of a vehicle file:
        nested dictionaries for tables (``cg``, ``front_axle``, ...), lists of
        dictionaries for ``mass`` and ``tank``. Raises VehicleError."""
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str:
        """``"conventional"`` or ``"articulated"``."""
    @property
    def mass_kg(self) -> float:
        """Total mass, kg."""
    @property
    def rigid(self) -> bool:
        """True for one rigid body on rigid contacts (closed forms, batch kernel)."""

def circle(
    vehicle: Vehicle,
    radius: float,
    slopes: ArrayLike,
    phis: ArrayLike,
    speed: float = 0.0,
    accel: float = 0.0,
    index: str = "physical",
    margins: bool = True,
    loads: bool = False,
) -> dict[str, Any]:
    """The circle study (``tipover circle``): the rear axle centre runs
    anticlockwise on a circle of ``radius`` m (at most 10 000) on a plane of
    each slope in ``slopes`` (degrees, [0, 90)), at each angular position in
    ``phis`` (degrees; 90 is the lowest point of the circle, 270 the
    highest). ``speed`` (m/s, |v| <= 50) and ``accel`` (m/s^2, |a| <= 50)
    add the centre of gravity's acceleration to gravity (physical index
    only). ``index`` is ``"physical"`` or ``"paper"`` (the publication's
    construction; margins stay physical).

    Returns arrays of shape (len(slopes), len(phis)):
    ``si_roll``, ``si_pitch`` (percent, float64), ``roll_margin_deg``,
    ``pitch_margin_deg`` (degrees; with ``margins=True``), ``roll_edge``,
    ``pitch_edge`` (codes into EDGE_NAMES), ``support`` (SUPPORT_NAMES),
    ``roll_part`` (PART_NAMES), ``ok`` (bool: the point was computed; NaN
    and -1 where not). With ``loads=True`` (the statics core's equilibrium
    per point, about 50 us each): ``loads_n`` (len(slopes), len(phis), 4) in
    N (rear left, rear right, front left, front right), ``ltr`` and
    ``friction_demand`` (NaN where the vehicle has no static equilibrium).
    Also the steering used (``steer_left_deg``, ``steer_right_deg``,
    ``articulation_deg``), ``n_failed`` and ``failures``, a list of (slope,
    phi, message) of the first 1000 failed points.

    A rigid vehicle goes through the batch kernel (at most MAX_POINTS
    points); a jointed or sprung one, or ``loads=True``, through the statics
    core point by point (at most MAX_CORE_POINTS).
    """

def circle_support(vehicle: Vehicle, radius: float, index: str = "physical") -> dict[str, Any]:
    """The support polygon of the vehicle steered for the circle of
    ``radius`` m (``index="paper"``: with the publication's articulation), in
    the rear body's frame (rear axle centre, x forward, y left; m):
    ``vertices_m`` (n, 2) anticlockwise, per edge ``edge_start_m`` (n, 2),
    ``edge_inward`` (n, 2, unit normals into the polygon), ``edge_d0_m`` (the
    centre of gravity's foot's distance, m) and ``edge_side`` (EDGE_NAMES),
    ``cg_m`` (x, y, height) and ``rigid`` (the closed form applies). On the
    circle scenario's plane of slope a, at position phi, gravity in this
    frame is g (sin a cos phi, -sin a sin phi, -cos a) (standing still), and
    SI_i = 100 d_i(P) / d_i(P0) with P = cg + g_xy h / -g_z."""

def tilt(
    vehicle: Vehicle, headings: ArrayLike, friction: Optional[float] = None
) -> dict[str, npt.NDArray[Any]]:
    """The stability map on the statics core (``tipover tilt``): for each
    heading (degrees from uphill to the nose, anticlockwise; at most 3600)
    the plane is tilted from level until the vehicle goes over. ``friction``
    (above 0, at most 10) adds where the tyres slide.

    Arrays of len(headings): ``heading_deg``, ``overturn_deg`` (NaN: no tip),
    ``outcome`` (OUTCOME_NAMES), ``rolls_away_deg``, ``edge`` (EDGE_NAMES),
    ``part`` (PART_NAMES), ``first_lift_deg``, ``lift`` (TYRE_NAMES),
    ``stop_deg``, ``slide_deg`` (degrees, NaN where none) and ``first``
    (FIRST_NAMES; -1 without friction).
    """

def overturn(
    vehicle: Vehicle, heading: float, friction: Optional[float] = None
) -> dict[str, Any]:
    """One heading of ``tilt`` as a dictionary of names and numbers (None
    where there is none), with ``events``: a list of (event, tyre or None,
    angle in degrees) in the order they happen."""

def static_overturn(vehicle: Vehicle, headings: ArrayLike) -> dict[str, npt.NDArray[Any]]:
    """The closed-form static overturn angle of a rigid vehicle at each
    heading (degrees; at most 10 000 000): ``heading_deg``, ``overturn_deg``
    and ``edge`` (EDGE_NAMES). A jointed or sprung vehicle raises
    ValueError: use ``tilt``. Where ``tilt`` has the vehicle roll away on
    its wheels before it tips, this is the tip it would reach if held."""

def platform(
    vehicle: Vehicle,
    tilts: ArrayLike,
    rotation: float = 90.0,
    plates: Optional[Sequence[float]] = None,
    friction: Optional[float] = None,
) -> dict[str, Any]:
    """A tilting-platform test (``tipover platform``): the vehicle standing
    straight at ``rotation`` degrees from the deck's uphill, on four
    ``plates`` (m, rear left, rear right, front left, front right, each
    within +-1), the deck tilted from level. At each tilt of ``tilts``
    (degrees in [0, 89], at most 10 000; up to the overturn): ``tilt_deg``,
    ``loads_n`` (n, 4) in N and ``joint_deg``; then ``events`` (event, tyre,
    angle in degrees), ``outcome`` ("tip", "rolls-away", "held-by-friction"
    or "stable") and ``overturn_deg`` (None unless it tips)."""

def dynamic(
    vehicle: Vehicle,
    scenario: str,
    slope: Optional[float] = None,
    speed: Optional[float] = None,
    height: Optional[float] = None,
    side: str = "left",
    duration: Optional[float] = None,
    dt: float = 5e-4,
    rate_hz: Optional[float] = None,
    imu_at: Optional[tuple[float, float, float]] = None,
) -> dict[str, Any]:
    """A scenario of the dynamic model (``tipover dynamic``, MODEL section
    11): ``scenario`` "roll", "drop", "bump" or "tilt-ramp"; ``slope``
    degrees (-60 to 60; roll 0; tilt-ramp the final slope, default 45);
    ``speed`` m/s (bump, 0.1 to 20, default 4); ``height`` m (drop depth or
    bump height, 0 to 5; needed for those); ``side`` "left" (uphill) or
    "right"; ``duration`` s; ``dt`` s (1e-6 to 0.01, checked against the
    vehicle's stiffest rate); ``rate_hz`` samples a second (default 1000);
    ``imu_at`` (x, y, z) m in the (rear) body's frame.

    Arrays of the n samples: ``t_s``, ``slope_deg``, ``roll_deg``,
    ``pitch_deg``, ``yaw_deg``, ``world_roll_deg``, ``joint_deg``,
    ``joint_rate_deg_s``, ``position_m`` (n, 3), ``velocity_m_s`` (n, 3),
    ``speed_m_s``, ``point_normal_n`` (n, 8), ``wheel_normal_n`` (n, 4),
    ``wheel_lateral_n`` (n, 4), ``ltr_rear``, ``ltr_front``, ``ltr``,
    ``stop_torque_n_m``, ``kinetic_j``, ``potential_j``, ``dissipated_j``,
    ``ground_work_j``, ``imu_specific_force_m_s2`` (n, 3, m/s^2) and
    ``imu_rate_rad_s`` (n, 3); ``summary`` (the fields of ``tipover dynamic
    --summary json``) and ``notes`` (estimates for fields not given)."""

def critical(
    vehicle: Vehicle,
    scenario: str,
    slopes: Sequence[float],
    speeds: Optional[Sequence[float]] = None,
    side: str = "left",
    dt: float = 5e-4,
) -> dict[str, npt.NDArray[Any]]:
    """Critical heights of a "drop" or a "bump" (``tipover dynamic
    critical``): doubling from 0.05 m, then bisection to 2 mm. Arrays of
    shape (len(slopes), len(speeds)): ``critical_m`` (NaN: no overturn up to
    3.2 m), ``lo_m``, ``hi_m``, ``runs``; with ``slope_deg`` and
    ``speed_m_s``. At most 400 cells, on all cores."""

class MonitorOutput:
    """The monitor's answer for one sample (None: no value yet)."""

    t_s: float
    level: str
    reason: str
    fault: Optional[str]
    degraded: Optional[str]
    roll_deg: Optional[float]
    pitch_deg: Optional[float]
    si_static_roll: Optional[float]
    si_static_pitch: Optional[float]
    si_dynamic_roll: Optional[float]
    si_dynamic_pitch: Optional[float]
    margin_static_roll_deg: Optional[float]
    margin_static_pitch_deg: Optional[float]
    margin_dynamic_roll_deg: Optional[float]
    margin_dynamic_pitch_deg: Optional[float]
    si: Optional[float]
    si_rate_per_s: Optional[float]
    time_to_danger_s: Optional[float]
    duplicates: int
    """Repeated timestamps so far: each is not used, and its output repeats
    the last one with reason "duplicate"."""

class Monitor:
    """The real-time monitor (``tipover monitor``): IMU samples in, attitude,
    indices and a warning level out."""

    def __init__(
        self,
        vehicle: Vehicle,
        rate_hz: float = 100.0,
        accel_range_g: float = 16.0,
        gyro_range_dps: float = 2000.0,
        mount_yaw_deg: float = 0.0,
        mount_pitch_deg: float = 0.0,
        mount_roll_deg: float = 0.0,
        caution_si: Optional[float] = None,
        danger_si: Optional[float] = None,
        hysteresis: Optional[float] = None,
        dwell_s: Optional[float] = None,
        lead_s: Optional[float] = None,
    ) -> None:
        """Settings as ``tipover monitor``'s flags (mounting angles within 360
        degrees either way, hysteresis 0 to 100 points, dwell 0 to 60 s,
        lead 0 to 10 s); bad ones raise ValueError."""
    def update(
        self,
        t: float,
        acc: Sequence[float],
        gyro: Sequence[float],
        speed: Optional[float] = None,
        articulation_deg: Optional[float] = None,
        steer_deg: Optional[float] = None,
    ) -> MonitorOutput:
        """One sample: time (s), specific force (m/s^2, sensor axes, 1 g up
        at rest), angular rate (rad/s), speed (m/s), articulation and
        steering (degrees). Bad numbers are faults in the answer."""
    def run(self, samples: npt.ArrayLike) -> dict[str, Any]:
        """A whole log: n rows of t, ax, ay, az, gx, gy, gz (s, m/s^2,
        rad/s), optionally speed, articulation_deg, steer_deg (NaN: not
        known); at most 10 000 000 rows. float64 arrays of length n (NaN: no
        value) named as MonitorOutput's numbers, and int8 codes: ``level``
        into LEVEL_NAMES, ``reason`` into REASON_NAMES, ``fault`` into
        FAULT_NAMES and ``degraded`` into DEGRADED_NAMES (-1: none); also
        ``duplicates``. The outputs are allocated before the log is run,
        about 110 bytes a row; a log too large for memory is a MemoryError."""
    @property
    def duplicates(self) -> int: ...

def riskmap_depth(vehicle: Vehicle, cell_size: float) -> int:
    """How many cells a block needs around it so that every cell's vehicle
    (at all headings) stands on heights inside the block: the ``depth`` for
    ``dask.array.map_overlap``. ``cell_size`` in m."""

def riskmap_block(
    vehicle: Vehicle,
    heights: ArrayLike,
    cell_size: float,
    headings: int = 24,
    speed: float = 0.0,
    turn_radius: Optional[float] = None,
) -> dict[str, Any]:
    """The risk map of a block of a projected elevation model, as the bands
    of ``tipover riskmap``.

    ``heights`` is a 2-D array (rows, columns; row 0 north; m; NaN nodata)
    on square cells of ``cell_size`` m. The vehicle's rear axle centre is
    put at each cell's centre, at ``headings`` headings from east
    anticlockwise, and optionally driving a turn of ``turn_radius`` m at
    ``speed`` m/s either way.

    Returns arrays shaped like ``heights``: ``margin_deg`` (smallest tilt
    margin over the headings, deg), ``bearing_deg`` (heading where it
    occurs, anticlockwise from east, deg), ``si_min`` (smallest SI,
    percent), ``status`` (int8: 0 stands, 1 cannot stand, 2 no data, 3 held
    by friction, 4 no answer from the statics core). A cell's numbers
    depend only on the heights within ``riskmap_depth`` cells of it, bit for
    bit, so a map computed block by block with that overlap equals the
    whole one (examples/python/riskmap_dask.py)."""


# Test-station procedures (``tipover check``, MODEL section 14). Each
# returns the CLI's JSON document as a dictionary, with the same keys:
# ``procedure``, ``document``, ``clause`` and ``clause_status`` (what was
# found of the clause's text), the results, ``verdict``, ``inputs`` and
# ``notes`` (the CLI's warnings); numbers unrounded, where the CLI rounds
# them. Raises ValueError naming the bad argument, or the vehicle file's
# missing field and the procedure.

def check_cog(
    wheelbase_m: float,
    raised_front_m: float,
    raised_rear_n: float,
    loaded_radius_m: float,
    level_front_n: Optional[float] = None,
    level_rear_n: Optional[float] = None,
    *,
    front_loaded_radius_m: Optional[float] = None,
    level_wheels_n: Optional[Sequence[float]] = None,
    front_track_m: Optional[float] = None,
    rear_track_m: Optional[float] = None,
    scale_resolution_n: float = 0.0,
    lift_sd_m: float = 0.0,
) -> dict[str, Any]:
    """The centre of gravity from axle weighing (``tipover check cog``):
    loads in N on level ground (axles, or ``level_wheels_n`` rear left,
    rear right, front left, front right with both tracks in m) and the rear
    axle's with the front wheels lifted ``raised_front_m`` on blocks.
    Returns ``forward_m`` from the rear axle centre, ``height_m`` above the
    ground, ``left_m`` (per-wheel loads), each with its ``*_sd_m`` from the
    scale's resolution (N) and the lift's sd (m), ``lift_deg``,
    ``lift_too_small`` (the height's sd above 10 mm) and
    ``lift_for_max_sd_m`` (the lift that would make it 10 mm)."""

def check_ballast(
    vehicle: Vehicle,
    *,
    rear_mass_kg: Optional[float] = None,
    rear_distance_m: Optional[float] = None,
    front_mass_kg: Optional[float] = None,
    front_distance_m: Optional[float] = None,
    front_ballast_distance_m: Optional[float] = None,
    rear_ballast_distance_m: Optional[float] = None,
) -> dict[str, Any]:
    """Ballast and axle loads with implements, as the operator manuals give
    it (``tipover check ballast``; a conventional tractor; implements from
    the arguments or the file's ``[[mass]]`` entries): ``front_axle_share``,
    ``min_front_ballast_kg`` (front axle at least 20 % of the unladen mass),
    ``min_rear_ballast_kg`` (rear axle 45 %), the actual loads in kg,
    ``checks`` against the file's permitted loads and tyre capacities, and
    ``verdict``."""

def check_lateral(
    vehicle: Vehicle,
    threshold_deg: float = 38.0,
    tyre_stiffness: Optional[Sequence[float]] = None,
) -> dict[str, Any]:
    """The codes' lateral stability test (``tipover check lateral``): per
    side downhill the platform's angle at overturn (degrees) against
    ``threshold_deg``, the static overturning angle as tipover reads ISO
    16231-2, their difference, and the angle on each tyre stiffness (N/m,
    at most 4; None: 1e6 and 2e5)."""

def check_rolling(
    vehicle: Vehicle, restitution: float = 0.2, allowance_m: float = 0.2
) -> dict[str, Any]:
    """The codes' non-continuous rolling calculation on a slope of 1 in 1.5
    (``tipover check rolling``): per side downhill ``rolling``
    ("continuous" or "non-continuous"), ``impacts`` (angular velocity in
    rad/s and kinetic energy in J before and after each), and
    ``energy_margin_j``."""
