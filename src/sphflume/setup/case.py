"""Case files: TOML, checked by a pydantic schema.

A case file is read once, validated here, and from then on only the validated ``Case`` flows
down the chain (case → particles → simulation → files). Every error names the file, the key
and the reason, in one line: :class:`CaseError`.
"""
from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from sphflume.physics import diffusion, kernels, viscosity

Pair = tuple[float, float]
KernelName = Literal[tuple(kernels.KERNELS)]  # type: ignore[valid-type]
ViscosityName = Literal[tuple(viscosity.MODELS)]  # type: ignore[valid-type]
DiffusionName = Literal[tuple(diffusion.MODELS)]  # type: ignore[valid-type]


class CaseError(Exception):
    """A case that cannot be run: ``file: key: reason``."""

    def __init__(self, file: str, key: str, reason: str):
        self.file, self.key, self.reason = str(file), key, reason
        super().__init__(f"{self.file}: {key}: {reason}" if key else f"{self.file}: {reason}")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _ordered(v: Pair, what: str = "range") -> Pair:
    lo, hi = v
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"{what} must be finite, got {list(v)}")
    if not lo < hi:
        raise ValueError(f"{what} must be [min, max] with min < max, got {list(v)}")
    return v


class Domain(_Strict):
    """The box [m] that fluid particles may occupy; leaving it stops the run."""
    x: Pair
    z: Pair

    _check = field_validator("x", "z")(lambda v: _ordered(v))


class Fluid(_Strict):
    rho0: float = Field(1000.0, gt=0, description="reference density [kg/m³]")
    gravity: float = Field(9.81, ge=0, description="gravitational acceleration [m/s²], along −z")
    gamma: float = Field(7.0, gt=1, description="Tait exponent (eq 3-31)")
    nu: float = Field(1.0e-6, ge=0, description="kinematic viscosity [m²/s]")


class Resolution(_Strict):
    """Particle spacing and smoothing length: h = coef_h·√(dx²+dz²) (SPHysics) or h = coef_dx·dx."""
    dx: float = Field(gt=0, description="particle spacing along x [m]")
    dz: float | None = Field(None, gt=0, description="particle spacing along z [m]; default dx")
    coef_h: float | None = Field(None, gt=0)
    coef_dx: float | None = Field(None, gt=0)
    anchor: Pair | None = Field(None, description="a lattice corner [m] (walls on lattice lines sit "
                                "exactly); default: the domain's lower-left corner")

    @model_validator(mode="after")
    def _one_h_rule(self):
        if (self.coef_h is None) == (self.coef_dx is None):
            raise ValueError("give exactly one of coef_h (h = coef_h·√(dx²+dz²)) or coef_dx (h = coef_dx·dx)")
        return self

    @property
    def spacing_z(self) -> float:
        return self.dz if self.dz is not None else self.dx

    @property
    def h(self) -> float:
        """Smoothing length [m]."""
        if self.coef_h is not None:
            return self.coef_h * math.hypot(self.dx, self.spacing_z)
        return self.coef_dx * self.dx


class EquationOfState(_Strict):
    """Speed of sound: c0 = coef_sound·√(g·depth) (eq 3-33) or given directly."""
    coef_sound: float | None = Field(None, gt=0)
    depth: float | None = Field(None, gt=0, description="depth H in eq 3-33 [m]; default: the deepest fluid region")
    c0: float | None = Field(None, gt=0, description="speed of sound [m/s]")

    @model_validator(mode="after")
    def _one_rule(self):
        if (self.coef_sound is None) == (self.c0 is None):
            raise ValueError("give exactly one of coef_sound or c0")
        if self.c0 is not None and self.depth is not None:
            raise ValueError("depth is used only with coef_sound")
        return self


class Scheme(_Strict):
    """The SPH scheme as a composition of named options."""
    kernel: KernelName = "wendland_c2"
    integrator: Literal["verlet", "symplectic"] = "symplectic"
    verlet_euler_every: int = Field(40, ge=1, description="Verlet: one Euler step every N (eqs 3-19…3-22)")
    viscosity: ViscosityName = "artificial"
    alpha: float | None = Field(None, ge=0, le=1, description="artificial viscosity α (eq 3-29); default 0.01")
    density_diffusion: DiffusionName = "fourtakas"
    delta: float | None = Field(None, ge=0, le=1, description="δ-SPH coefficient; default 0.1")
    smagorinsky: float = Field(0.12, gt=0, description="SPS Smagorinsky constant Cs")
    blending: float = Field(0.0066, ge=0, description="SPS blending constant CI")
    cfl: float = Field(0.2, gt=0, le=1, description="CFL number ζ (eq 3-23)")
    boundary: Literal["dbc", "mdbc"] = Field("dbc", description="dbc: boundary particles integrate "
                                             "continuity (Crespo et al. 2007); mdbc: their density is "
                                             "extrapolated from a ghost node in the fluid (English et al. 2021)")
    wall_velocity: Literal["wall", "free_slip", "no_slip"] = Field(
        "free_slip", description="mDBC: the velocity fixed walls show the fluid (mdbc.SLIP_MODES)")
    precision: Literal["float64", "float32"] = "float64"

    @model_validator(mode="after")
    def _options_belong(self):
        if self.alpha is not None and self.viscosity != "artificial":
            raise ValueError(f"alpha applies to viscosity = 'artificial' only, not '{self.viscosity}'")
        if self.delta is not None and self.density_diffusion == "none":
            raise ValueError("delta applies only when density_diffusion is 'molteni' or 'fourtakas'")
        return self

    @property
    def alpha_value(self) -> float:
        return 0.01 if self.alpha is None else self.alpha

    @property
    def delta_value(self) -> float:
        return 0.1 if self.delta is None else self.delta


class Time(_Strict):
    end: float = Field(gt=0, description="end time [s]")
    output_interval: float = Field(gt=0, description="interval between particle outputs [s]")


class Output(_Strict):
    folder: str = Field("sphflume_out", min_length=1)
    vtk: bool = True


class Stability(_Strict):
    rho_min: float = Field(0.7, gt=0, lt=1, description="lowest allowed ρ/ρ0")
    rho_max: float = Field(1.3, gt=1, description="highest allowed ρ/ρ0")
    dt_min: float | None = Field(None, gt=0, description="time-step floor [s]; default 1e-3 × the initial CFL step")


class FluidBox(_Strict):
    type: Literal["box"]
    x: Pair
    z: Pair
    velocity: Pair = (0.0, 0.0)
    _check = field_validator("x", "z")(lambda v: _ordered(v))


def _polygon(points: list[Pair]) -> list[Pair]:
    if len(points) < 3:
        raise ValueError(f"a polygon needs at least 3 points, got {len(points)}")
    area = 0.5 * sum(x0 * z1 - x1 * z0 for (x0, z0), (x1, z1) in zip(points, points[1:] + points[:1]))
    if abs(area) <= 0.0:
        raise ValueError("polygon has zero area")
    if not all(math.isfinite(c) for p in points for c in p):
        raise ValueError("polygon points must be finite")
    return points


class FluidPolygon(_Strict):
    type: Literal["polygon"]
    points: list[Pair]
    velocity: Pair = (0.0, 0.0)
    _check = field_validator("points")(lambda v: _polygon(v))


class StillWater(_Strict):
    """All of the domain below ``level`` that no solid occupies (water over a beach, say)."""
    type: Literal["still_water"]
    level: float
    x: Pair | None = None
    _check = field_validator("x")(lambda v: v if v is None else _ordered(v))


FluidRegion = Annotated[Union[FluidBox, FluidPolygon, StillWater], Field(discriminator="type")]


class Tank(_Strict):
    """Walls around the box x × z, on the named sides, outside it."""
    type: Literal["tank"]
    x: Pair
    z: Pair
    walls: list[Literal["left", "right", "bottom", "top"]] = ["left", "right", "bottom"]
    _check = field_validator("x", "z")(lambda v: _ordered(v))

    @field_validator("walls")
    @classmethod
    def _walls(cls, v):
        if not v:
            raise ValueError("a tank needs at least one wall")
        if len(set(v)) != len(v):
            raise ValueError(f"walls named twice: {v}")
        return v


class SolidBox(_Strict):
    type: Literal["box"]
    x: Pair
    z: Pair
    _check = field_validator("x", "z")(lambda v: _ordered(v))


class SolidPolygon(_Strict):
    """A solid body (beach, seawall, wall) bounded by the polygon."""
    type: Literal["polygon"]
    points: list[Pair]
    _check = field_validator("points")(lambda v: _polygon(v))


class Wall(_Strict):
    """A vertical wall: faces at x[0] and x[1], from z[0] up to its crest z[1]."""
    type: Literal["wall"]
    x: Pair
    z: Pair
    _check = field_validator("x", "z")(lambda v: _ordered(v))


class Seawall(_Strict):
    """Trapezoidal seawall: front face rising from the toe at ``front_slope`` (horizontal per
    vertical, 4 for 1:4) to the crest, a crest ``crest_width`` wide, a back face falling at
    ``back_slope`` to ``back_z``; the body reaches down to ``base_z`` (into a beach under it)."""
    type: Literal["seawall"]
    toe: Pair
    front_slope: float = Field(gt=0)
    crest_z: float
    crest_width: float = Field(ge=0)
    back_slope: float = Field(gt=0)
    back_z: float | None = None
    base_z: float | None = None

    @model_validator(mode="after")
    def _levels(self):
        back = self.toe[1] if self.back_z is None else self.back_z
        if not self.crest_z > max(self.toe[1], back):
            raise ValueError(f"crest_z = {self.crest_z} must be above the toe ({self.toe[1]}) and back ({back}) levels")
        if self.base_z is not None and self.base_z > min(self.toe[1], back):
            raise ValueError(f"base_z = {self.base_z} must not be above the toe or back level")
        return self


class Beach(_Strict):
    """Piecewise-linear bed profile through ``points`` (x increasing), solid down to ``base_z``."""
    type: Literal["beach"]
    points: list[Pair] = Field(min_length=2)
    base_z: float

    @model_validator(mode="after")
    def _profile(self):
        xs = [p[0] for p in self.points]
        if any(b <= a for a, b in zip(xs, xs[1:])):
            raise ValueError("beach points must have strictly increasing x")
        if self.base_z >= min(p[1] for p in self.points):
            raise ValueError(f"base_z = {self.base_z} must be below every profile point")
        return self


class Mound(_Strict):
    toe_x: float
    base_z: float
    height: float = Field(gt=0)
    crest_width: float = Field(gt=0)
    front_slope: float = Field(gt=0, description="horizontal per vertical")
    back_slope: float = Field(gt=0, description="horizontal per vertical")


class CaissonBox(_Strict):
    x: float = Field(description="front face of the caisson [m]")
    width: float = Field(gt=0)
    height: float = Field(gt=0)


class CaissonOnMound(_Strict):
    """A rectangular caisson standing on the crest of a trapezoidal (impermeable) mound."""
    type: Literal["caisson"]
    mound: Mound
    caisson: CaissonBox

    @model_validator(mode="after")
    def _on_crest(self):
        m, c = self.mound, self.caisson
        c0 = m.toe_x + m.front_slope * m.height
        if not (c0 - 1e-9 <= c.x and c.x + c.width <= c0 + m.crest_width + 1e-9):
            raise ValueError(f"caisson [{c.x}, {c.x + c.width}] does not stand on the mound crest "
                             f"[{c0}, {c0 + m.crest_width}]")
        return self


Solid = Annotated[Union[Tank, SolidBox, SolidPolygon, Wall, Seawall, Beach, CaissonOnMound],
                  Field(discriminator="type")]


class GoringPistonMaker(_Strict):
    """Piston wavemaker for a solitary wave (Goring 1978, thesis eqs 5-6 … 5-11). The board's
    face starts at ``x`` and spans ``z``; its boundary layers lie behind the face (x smaller)."""
    type: Literal["goring_piston"]
    x: float
    z: Pair
    wave_height: float = Field(gt=0, description="target solitary wave height H [m]")
    depth: float = Field(gt=0, description="still-water depth h at the board [m]")
    start: float = Field(0.0, ge=0, description="time the stroke starts [s]")
    theory: Literal["boussinesq", "rayleigh", "grimshaw"] = Field(
        "boussinesq", description="solitary-wave profile the board makes: Boussinesq's (Goring 1978, "
        "the thesis), Rayleigh's (Guizien & Barthélemy 2002) or Grimshaw's third-order (1971)")
    _check = field_validator("z")(lambda v: _ordered(v))

    @model_validator(mode="after")
    def _ratio(self):
        if not self.wave_height / self.depth <= 0.78:
            raise ValueError(f"wave_height/depth = {self.wave_height / self.depth:.3g}: a solitary wave "
                             "breaks above H/h ≈ 0.78")
        return self


class RegularPistonMaker(_Strict):
    """Piston making regular waves (linear theory, Biesel transfer function), with a ramp."""
    type: Literal["regular_piston"]
    x: float
    z: Pair
    wave_height: float = Field(gt=0)
    period: float = Field(gt=0)
    depth: float = Field(gt=0)
    ramp: float | None = Field(None, gt=0, description="start-up ramp [s]; default two periods")
    start: float = Field(0.0, ge=0)
    _check = field_validator("z")(lambda v: _ordered(v))


class FilePistonMaker(_Strict):
    """Piston following a motion file: t, X[, U] (SPHysics' format or CSV), path relative to
    the case file."""
    type: Literal["file_piston"]
    x: float
    z: Pair
    file: str = Field(min_length=1)
    _check = field_validator("z")(lambda v: _ordered(v))


class FileFlapMaker(_Strict):
    """Flap hinged at (x, hinge_z), turning rigidly; the file gives t, X[, U]: the horizontal
    displacement [m] (and velocity [m/s]) of the board at height ``reference_z`` (default: the
    board's top), so the angle from the vertical is atan(X / (reference_z − hinge_z))."""
    type: Literal["file_flap"]
    x: float
    z: Pair
    file: str = Field(min_length=1)
    hinge_z: float | None = Field(None, description="hinge height [m]; default z[0]")
    reference_z: float | None = Field(None, description="height of the displacement in the file [m]; default z[1]")
    _check = field_validator("z")(lambda v: _ordered(v))

    @model_validator(mode="after")
    def _above_hinge(self):
        hz = self.z[0] if self.hinge_z is None else self.hinge_z
        rz = self.z[1] if self.reference_z is None else self.reference_z
        if not rz > hz:
            raise ValueError(f"reference_z = {rz} must be above the hinge (hinge_z = {hz})")
        return self


Wavemaker = Annotated[Union[GoringPistonMaker, RegularPistonMaker, FilePistonMaker, FileFlapMaker],
                      Field(discriminator="type")]


class Gate(_Strict):
    """Dam-break gate occupying the box x × z: removed at once at ``open_at`` or, with
    ``lift_speed``, lifted vertically at that speed [m/s]."""
    x: Pair
    z: Pair
    open_at: float = Field(0.0, ge=0)
    lift_speed: float | None = Field(None, gt=0)
    _check = field_validator("x", "z")(lambda v: _ordered(v))


class PressureProbe(_Strict):
    """Pressure at a point [m], by kernel interpolation with Shepard normalisation over the
    fluid particles: p = Σ Vⱼ pⱼ W / Σ Vⱼ W."""
    name: str = Field(min_length=1)
    x: float
    z: float


class FaceProbes(_Strict):
    """Pressure probes along a named face of a solid (``faces``): at the given x (sloping or
    horizontal faces) or z (vertical faces) positions on the face, or ``count`` points spread
    evenly along it, each moved ``offset`` [m] off the face into the fluid. Probe k is named
    ``{name}{k+1}``."""
    name: str = Field(min_length=1)
    solid: int = Field(ge=0, description="index into solids")
    face: str = Field(min_length=1)
    x: list[float] | None = None
    z: list[float] | None = None
    count: int | None = Field(None, ge=1)
    offset: float = Field(0.0, ge=0, description="distance off the face along its normal [m]")

    @model_validator(mode="after")
    def _one_rule(self):
        if sum(v is not None for v in (self.x, self.z, self.count)) != 1:
            raise ValueError("give exactly one of x, z or count")
        return self


class ForceProbe(_Strict):
    """Fluid force on one of the case's solids [N per m width, or on ``width`` b].

    method = "boundary": the sum of the fluid's pressure and viscous forces on the solid's
    boundary particles. method = "sampling": the thesis' sampling-volume method on one face
    (eqs 5-1 … 5-5): a column of sample boxes (``box`` = [across, along] the face [m]) centred
    ``offset`` off the face, along the face between heights ``z``; each box's mean particle
    pressure times its length along the face, acting along the face's inward normal."""
    name: str = Field(min_length=1)
    solid: int = Field(ge=0, description="index into solids")
    method: Literal["boundary", "sampling"] = "boundary"
    width: float = Field(1.0, gt=0, description="width b the force acts on [m]")
    face: str | None = None
    offset: float | None = Field(None, gt=0, description="sampling: column centre off the face [m]; default dx")
    box: Pair | None = Field(None, description="sampling: box size across × along the face [m]; default 2dx × 2dz")
    z: Pair | None = Field(None, description="sampling: height range [m]; default the whole face")
    extrapolate: bool | None = Field(None, description="sampling: extrapolate p̄ to the face from a "
                                     "second column at twice the offset; default true")

    @model_validator(mode="after")
    def _method_options(self):
        if self.method == "sampling" and self.face is None:
            raise ValueError("method = 'sampling' needs face")
        if self.method == "boundary" and any(v is not None for v in (self.face, self.offset, self.box, self.z,
                                                                      self.extrapolate)):
            raise ValueError("face, offset, box, z and extrapolate apply to method = 'sampling' only")
        if self.box is not None and not (self.box[0] > 0 and self.box[1] > 0):
            raise ValueError(f"box must be two positive lengths, got {list(self.box)}")
        if self.z is not None:
            _ordered(self.z)
        return self


class VelocityProfile(_Strict):
    """Mean fluid velocity in ``boxes`` sample boxes stacked over the heights ``z`` at ``x``,
    each ``width`` wide (default 2 dx) (the thesis' VELOCITY option)."""
    name: str = Field(min_length=1)
    x: float
    z: Pair
    boxes: int = Field(10, ge=1)
    width: float | None = Field(None, gt=0)
    _check = field_validator("z")(lambda v: _ordered(v))


class Overtopping(_Strict):
    """Volume of water [m³ per m width] that has crossed the section at ``x`` (net, towards +x)
    since t = 0, and the discharge Q = dV/dt [m³/s per m]."""
    name: str = Field(min_length=1)
    x: float


class WaveGauge(_Strict):
    """Free-surface elevation at x: the highest z where the kernel-interpolated fluid fraction
    Σ Vⱼ W(r − rⱼ) reaches 0.5."""
    name: str = Field(min_length=1)
    x: float


class DampingZone(_Strict):
    """A numerical absorbing beach (``damping``): the fluid's velocity relaxes to rest at a rate
    rising as ξ² from 0 at x[0] to ``strength`` at x[1] and beyond (x[1] < x[0]: damps leftwards)."""
    x: Pair = Field(description="[start, full] [m]: no damping at start, the full rate from full on")
    strength: float = Field(10.0, gt=0, description="full relaxation rate β [1/s]")

    @field_validator("x")
    @classmethod
    def _distinct(cls, v):
        if v[0] == v[1]:
            raise ValueError(f"start and full positions are the same ({v[0]} m): the zone has no length")
        return v


class Case(_Strict):
    """A validated case. ``source`` is the file it came from (for error messages)."""
    name: str = Field(min_length=1)
    description: str = ""
    domain: Domain
    fluid: Fluid = Fluid()
    resolution: Resolution
    eos: EquationOfState
    scheme: Scheme = Scheme()
    time: Time
    output: Output = Output()
    stability: Stability = Stability()
    fluid_regions: list[FluidRegion] = Field(min_length=1)
    solids: list[Solid] = Field(min_length=1)
    wavemakers: list[Wavemaker] = []
    gates: list[Gate] = []
    gauges: list[WaveGauge] = []
    gauge_interval: float | None = Field(None, gt=0, description="sampling interval of gauges and probes [s]")
    pressure_probes: list[PressureProbe] = []
    face_probes: list[FaceProbes] = []
    forces: list[ForceProbe] = []
    velocity_profiles: list[VelocityProfile] = []
    overtopping: list[Overtopping] = []
    damping: list[DampingZone] = []
    pressure_interval: float | None = Field(None, gt=0, description="[s]; default gauge_interval")
    force_interval: float | None = Field(None, gt=0, description="[s]; default gauge_interval")
    velocity_interval: float | None = Field(None, gt=0, description="[s]; default gauge_interval")
    overtopping_interval: float | None = Field(None, gt=0, description="[s]; default gauge_interval")
    variants: dict[str, str] = Field({}, description="the variants applied (set by the loader)")
    source: str = "<memory>"

    @model_validator(mode="after")
    def _consistent(self):
        dx, dz = self.resolution.dx, self.resolution.spacing_z
        (x0, x1), (z0, z1) = self.domain.x, self.domain.z
        if dx > (x1 - x0) / 4 or dz > (z1 - z0) / 4:
            raise ValueError("resolution.dx/dz: spacing is coarser than a quarter of the domain")
        if self.time.output_interval > self.time.end:
            raise ValueError("time.output_interval: longer than time.end")
        names = [g.name for g in self.gauges]
        if len(set(names)) != len(names):
            raise ValueError("gauges: two gauges share a name")
        for k, g in enumerate(self.gauges):
            if not x0 <= g.x <= x1:
                raise ValueError(f"gauges[{k}] ({g.name}): x = {g.x} is outside the domain x = [{x0}, {x1}]")
        for k, dz_ in enumerate(self.damping):
            for v in dz_.x:
                if not x0 <= v <= x1:
                    raise ValueError(f"damping[{k}].x: {v} is outside the domain x = [{x0}, {x1}]")
        names = [g.name for g in self.pressure_probes]
        if len(set(names)) != len(names):
            raise ValueError("pressure_probes: two probes share a name")
        for k, pr in enumerate(self.pressure_probes):
            if not (x0 <= pr.x <= x1 and z0 <= pr.z <= z1):
                raise ValueError(f"pressure_probes[{k}] ({pr.name}): ({pr.x}, {pr.z}) is outside the domain")
        for k, fp in enumerate(self.forces):
            if fp.solid >= len(self.solids):
                raise ValueError(f"forces[{k}] ({fp.name}): solid = {fp.solid}, but there are only "
                                 f"{len(self.solids)} solids (indices 0…{len(self.solids) - 1})")
        for what, items in (("face_probes", self.face_probes), ("forces", self.forces)):
            for k, fp in enumerate(items):
                if fp.solid >= len(self.solids):
                    raise ValueError(f"{what}[{k}] ({fp.name}): solid = {fp.solid}, but there are only "
                                     f"{len(self.solids)} solids (indices 0…{len(self.solids) - 1})")
        for what, items in (("velocity_profiles", self.velocity_profiles), ("overtopping", self.overtopping)):
            names = [g.name for g in items]
            if len(set(names)) != len(names):
                raise ValueError(f"{what}: two share a name")
            for k, g in enumerate(items):
                if not x0 <= g.x <= x1:
                    raise ValueError(f"{what}[{k}] ({g.name}): x = {g.x} is outside the domain x = [{x0}, {x1}]")
        for k, vp in enumerate(self.velocity_profiles):
            if vp.z[0] < z0 or vp.z[1] > z1:
                raise ValueError(f"velocity_profiles[{k}] ({vp.name}): z = {list(vp.z)} leaves the domain z = [{z0}, {z1}]")
        for what, items in (("gauges", self.gauges), ("pressure", self.pressure_probes or self.face_probes),
                            ("force", self.forces), ("velocity", self.velocity_profiles),
                            ("overtopping", self.overtopping)):
            own = None if what == "gauges" else getattr(self, f"{what}_interval")
            if items and own is None and self.gauge_interval is None:
                raise ValueError(f"gauge_interval: required when {what} probes are given "
                                 f"(or give {what}_interval)" if what != "gauges" else
                                 "gauge_interval: required when gauges are given")
        return self

    def interval(self, what: str) -> float:
        """Sampling interval [s] of one kind of measurement (its own, else gauge_interval)."""
        own = None if what == "gauges" else getattr(self, f"{what}_interval")
        return own if own is not None else self.gauge_interval


# ----------------------------------------------------------------------------------------------
# Loading

def builtin_cases() -> dict[str, str]:
    """Built-in case names → their one-line description."""
    out = {}
    for entry in sorted(resources.files("sphflume.cases").iterdir(), key=lambda p: p.name):
        if entry.name.endswith(".toml"):
            raw = tomllib.loads(entry.read_text())
            out[entry.name[:-5]] = raw.get("description", "")
    return out


def _format_loc(loc: tuple, raw: dict) -> str:
    """Turn a pydantic error location into a dotted key, dropping union tags."""
    parts: list[str] = []
    node = raw
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
            node = node[item] if isinstance(node, list) and item < len(node) else None
            continue
        if isinstance(node, dict) and item not in node and node.get("type") == item:
            continue  # the discriminator tag pydantic inserts for tagged unions
        parts.append(("." if parts else "") + str(item))
        node = node.get(item) if isinstance(node, dict) else None
    return "".join(parts)


def _apply_overrides(raw: dict, overrides: dict | None, file: str) -> dict:
    """Set dotted keys; a number selects a list item: ``wavemakers.0.x``."""
    raw = copy.deepcopy(raw)
    for dotted, value in (overrides or {}).items():
        keys = dotted.split(".")
        node = raw
        for k in keys[:-1]:
            if isinstance(node, list):
                if not (k.isdigit() and int(k) < len(node)):
                    raise CaseError(file, dotted, f"'{k}' is not an index of that list (0…{len(node) - 1})")
                node = node[int(k)]
            else:
                node = node.setdefault(k, {})
            if not isinstance(node, (dict, list)):
                raise CaseError(file, dotted, "cannot override inside a non-table value")
        last = keys[-1]
        if isinstance(node, list):
            if not (last.isdigit() and int(last) < len(node)):
                raise CaseError(file, dotted, f"'{last}' is not an index of that list (0…{len(node) - 1})")
            node[int(last)] = value
        elif value == UNSET:
            node.pop(last, None)
        else:
            node[last] = value
    return raw


#: An override value that removes the key (a variant that drops an option of the base case).
UNSET = "__unset__"


#: Variant groups a case file may define: tables of dotted overrides, picked by name.
VARIANT_GROUPS = ("resolutions", "schemes", "domains")


def _apply_variants(raw: dict, chosen: dict | None, file: str) -> dict:
    """Pop the variant tables ([resolutions.preview], [schemes.thesis], …) and apply the chosen
    ones (a group's first variant when none is chosen); unknown names are a CaseError."""
    raw = dict(raw)
    chosen = dict(chosen or {})
    applied = {}
    for group in VARIANT_GROUPS:
        table = raw.pop(group, None)
        want = chosen.pop(group, None)
        if table is None:
            if want is not None:
                raise CaseError(file, group, f"this case defines no {group} (asked for '{want}')")
            continue
        if not isinstance(table, dict) or not table or not all(isinstance(v, dict) for v in table.values()):
            raise CaseError(file, group, "must be tables of dotted overrides, e.g. [resolutions.preview]")
        name = want if want is not None else next(iter(table))
        if name not in table:
            raise CaseError(file, group, f"no variant '{name}' (this case has: {', '.join(table)})")
        raw = _apply_overrides(raw, table[name], f"{file} [{group}.{name}]")
        applied[group] = name
    if chosen:
        raise CaseError(file, next(iter(chosen)), f"not a variant group (groups: {', '.join(VARIANT_GROUPS)})")
    if applied:
        raw["variants"] = applied
    return raw


def case_from_dict(raw: dict, file: str = "<memory>", overrides: dict | None = None,
                   variants: dict | None = None) -> Case:
    """Validate a raw case dictionary (as read from TOML); raise :class:`CaseError` if wrong.

    ``variants`` picks, per group (``VARIANT_GROUPS``), one of the case's variant tables,
    applied before ``overrides``."""
    raw = _apply_variants(raw, variants, file)
    raw = _apply_overrides(raw, overrides, file)
    if "source" in raw:
        raise CaseError(file, "source", "reserved key; do not set it in a case file")
    try:
        return Case(**raw, source=str(file))
    except ValidationError as err:
        e = err.errors()[0]
        key = _format_loc(e["loc"], raw)
        msg = e["msg"].removeprefix("Value error, ")
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing":
            msg = "required key is missing"
        elif e["type"] in ("literal_error", "union_tag_invalid"):
            msg = f"{msg} (got {e.get('input')!r})"
        more = f" (and {len(err.errors()) - 1} more problem(s))" if len(err.errors()) > 1 else ""
        raise CaseError(file, key, msg + more) from None
    except TypeError as err:  # e.g. a top-level key given as a non-table
        raise CaseError(file, "", str(err)) from None


def load_case(name_or_path: str | Path, overrides: dict | None = None, variants: dict | None = None) -> Case:
    """Load a built-in case by name, or a TOML case file by path, and validate it.

    ``overrides`` maps dotted keys to values (``{"resolution.dx": 0.005}``), applied before
    validation so that they are checked like the file itself.
    """
    text, file = _read(name_or_path)
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CaseError(file, "", f"not valid TOML: {err}") from None
    return case_from_dict(raw, file, overrides, variants)


def _read(name_or_path: str | Path) -> tuple[str, str]:
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise CaseError(str(p), "", "no such case file")
        try:
            return p.read_text(encoding="utf-8"), str(p)
        except (OSError, UnicodeDecodeError) as err:
            raise CaseError(str(p), "", f"cannot read: {err}") from None
    entry = resources.files("sphflume.cases") / f"{name_or_path}.toml"
    if not entry.is_file():
        known = ", ".join(builtin_cases())
        raise CaseError(str(name_or_path), "", f"neither a case file nor a built-in case (built-in: {known})")
    return entry.read_text(encoding="utf-8"), f"<built-in {name_or_path}>"
