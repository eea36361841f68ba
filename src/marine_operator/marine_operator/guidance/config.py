"""guidance's configuration: every parameter with its default, written once (``marine_common.configs``)."""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import param
from marine_operator.guidance.limits import LIMIT_NAMES

FROM_VESSEL = "0: IMCA M 220's sample limit at the vessel file's scale (guidance/limits.py)"


@dataclass(frozen=True)
class LimitParameters:
    """The operational limits as parameters (guidance/limits.py), for every node that judges by them."""

    position_warning_m: float = param(0.0, f"Position deviation warning (m); {FROM_VESSEL}")
    position_alarm_m: float = param(0.0, f"Position deviation alarm (m); {FROM_VESSEL}")
    heading_warning_deg: float = param(0.0, f"Heading deviation warning (deg); {FROM_VESSEL}")
    heading_alarm_deg: float = param(0.0, f"Heading deviation alarm (deg); {FROM_VESSEL}")
    thrust_load_warning: float = param(0.0, f"Thruster load warning (fraction); {FROM_VESSEL}")
    thrust_load_alarm: float = param(0.0, f"Thruster load alarm (fraction); {FROM_VESSEL}")

    def limits_given(self) -> dict[str, float]:
        """The limits set (non-zero), by name."""
        return {n: getattr(self, n) for n in LIMIT_NAMES if getattr(self, n) != 0.0}


@dataclass(frozen=True)
class GuidanceConfig(LimitParameters):
    """guidance parameters: the operator's guidance of the running graph (docs/pilot.md)."""

    vessel_file: str = param("", "Vessel description ('' the default); its scale sets the default limits")
    publish_period_s: float = param(0.1, "Sim seconds between two /guidance messages (a multiple of the plant's dt)")
