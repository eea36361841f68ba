"""Operational limits: warning and alarm levels of position, heading and thrust load.

The defaults are the sample limits of IMCA M 220 (guidance on operational
activity planning): position 3 m warning / 5 m alarm, heading 3 / 5 deg,
thrust load 45 % / 50 %. They are full-scale figures: lengths are
Froude-scaled by the vessel's ``scale`` lambda (the vessel file's key), so
Cybership II at 1:70 warns at 42.9 mm and alarms at 71.4 mm. Angles and
load fractions do not scale.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.finite import all_finite
from marine_common.froude import FroudeScale

IMCA_M220_FULL_SCALE = {  # IMCA M 220's sample limits, full scale
    "position_warning_m": 3.0,
    "position_alarm_m": 5.0,
    "heading_warning_deg": 3.0,
    "heading_alarm_deg": 5.0,
    "thrust_load_warning": 0.45,
    "thrust_load_alarm": 0.50,
}
LENGTHS = ("position_warning_m", "position_alarm_m")
LIMIT_NAMES = tuple(IMCA_M220_FULL_SCALE)  # every limit, by the name scenarios and parameters use
# (what, its warning, its alarm)
PAIRS = (
    ("position", "position_warning_m", "position_alarm_m"),
    ("heading", "heading_warning_deg", "heading_alarm_deg"),
    ("thrust_load", "thrust_load_warning", "thrust_load_alarm"),
)


@dataclass(frozen=True)
class OperationalLimits:
    position_warning_m: float
    position_alarm_m: float
    heading_warning_deg: float
    heading_alarm_deg: float
    thrust_load_warning: float  # fraction of a thruster's largest force in its direction
    thrust_load_alarm: float

    def __post_init__(self) -> None:
        for name, warning_name, alarm_name in PAIRS:
            warning, alarm = getattr(self, warning_name), getattr(self, alarm_name)
            if not (all_finite((warning, alarm)) and 0.0 < warning <= alarm):
                raise ValueError(f"limits: need 0 < {name} warning <= alarm, got {warning} and {alarm}")


def imca_defaults(scale: float) -> OperationalLimits:
    """IMCA M 220's sample limits for a vessel at Froude scale ``scale`` (lambda)."""
    froude = FroudeScale(scale)
    return OperationalLimits(**{k: froude.length_m(v) if k in LENGTHS else v for k, v in IMCA_M220_FULL_SCALE.items()})


def limits_with(scale: float, given: dict[str, float]) -> OperationalLimits:
    """The defaults of ``scale`` with the values ``given`` (model scale, as a scenario's ``limits``);
    ValueError naming an unknown key or a bad value."""
    names = set(LIMIT_NAMES)
    unknown = sorted(set(given) - names)
    if unknown:
        raise ValueError(f"limits: unknown key(s) {unknown} (known: {', '.join(sorted(names))})")
    base = imca_defaults(scale)
    return OperationalLimits(**{n: float(given.get(n, getattr(base, n))) for n in sorted(names)})
