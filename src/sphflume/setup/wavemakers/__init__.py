"""Wavemaker board motions, one law per module (thesis §5.3; Goring 1978).

A law offers ``displacement(t)`` [m] from the board's rest position and ``velocity(t)`` [m/s]
along its axis (pistons along x, gates along z), plus a ``describe()`` dict for the run record.
A flap (axis "flap") also offers ``angle(t)`` and ``angular_velocity(t)`` (counter-clockwise,
rad and rad/s) about its ``hinge``.
"""
from pathlib import Path

from sphflume.setup.wavemakers.flap import Flap
from sphflume.setup.wavemakers.from_file import FileMotion, MotionFileError
from sphflume.setup.wavemakers.gate import Gate
from sphflume.setup.wavemakers.goring import GoringPiston
from sphflume.setup.wavemakers.regular import RegularPiston


def from_case(spec, g: float, case_source: str = ""):
    """(motion law, axis) that a case's ``[[wavemakers]]`` or ``[[gates]]`` entry describes."""
    kind = getattr(spec, "type", "gate")
    if kind == "goring_piston":
        return GoringPiston(H=spec.wave_height, h=spec.depth, g=g, t_start=spec.start, theory=spec.theory), "x"
    if kind == "regular_piston":
        return RegularPiston(H=spec.wave_height, T=spec.period, h=spec.depth, g=g, t_start=spec.start,
                             ramp=spec.ramp if spec.ramp is not None else 2.0 * spec.period), "x"
    if kind in ("file_piston", "file_flap"):
        base = Path(case_source).parent if Path(case_source).is_file() else Path.cwd()
        motion = FileMotion.from_file(base / spec.file)
        if kind == "file_flap":
            hz = spec.z[0] if spec.hinge_z is None else spec.hinge_z
            rz = spec.z[1] if spec.reference_z is None else spec.reference_z
            return Flap(motion, hinge=(spec.x, hz), arm=rz - hz), "flap"
        return motion, "x"
    return Gate(open_at=spec.open_at, speed=spec.lift_speed), "z"


__all__ = ["Flap", "GoringPiston", "RegularPiston", "FileMotion", "MotionFileError", "Gate", "from_case"]
