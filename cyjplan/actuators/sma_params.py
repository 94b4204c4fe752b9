"""The SMA module's parameters: :class:`SmaParams` (the models are in :mod:`.sma`).

Values: Table III of the paper (density, specific heat, conductivity, expansion, the 90 degC
transition) and **[design]** values for the rest, reasons in ``docs/actuators.md``; all of them
in the ``[sma]`` table of ``robots/cyj_hand0/actuation.toml``. Units: [m], [kg], [J], [W],
[A], [ohm], [N], [Pa]; temperatures in [degC].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..exceptions import InvalidInput
from .defaults import from_file


@dataclass(frozen=True)
class SmaParams:
    """Parameters of one SMA module. Temperatures in [degC].

    Attributes:
        wire_diameter: Wire diameter, in [m]. [design] 0.38 mm.
        wire_length: Active length of one wire, in [m]. [design] 0.26 m.
        wire_count: Wires pulling in parallel. [design] 6 (three times the first design's
            two, for about 58 N at the tendon: the thumb's CMC modules hold grasps).
        branches: Parallel electrical branches the wires form, each a series string of
            ``wire_count / branches`` wires. [design] 3 (pairs in series, 8.6 V, 6 A).
        density: Wire density, in [kg/m^3]. Table III: 6.45 g/cm^3.
        specific_heat: Specific heat, in [J/(kg K)]. Table III: 837.
        thermal_conductivity: In [W/(m K)]. Table III: 18 (used for the Biot number).
        expansion_martensite: Thermal expansion of martensite, in [1/K]. Table III.
        expansion_austenite: Thermal expansion of austenite, in [1/K]. Table III.
        resistance_per_length: Electrical resistance per wire length, in [ohm/m].
            [design] 8.3 ohm/m (0.38 mm Ni-Ti).
        current: Heating current while the relay is on, in [A]. [design] 2.0 A.
        heat_transfer_coefficient: Convective coefficient to still air, in
            [W/(m^2 K)]. [design] 80.
        ambient_temperature: Air temperature, in [degC]. [design] 25.
        austenite_start: :math:`A_s`, in [degC]. [design] 88.
        austenite_finish: :math:`A_f`, in [degC]. [design] 98.
        martensite_start: :math:`M_s`, in [degC]. [design] 72.
        martensite_finish: :math:`M_f`, in [degC]. [design] 62.
        stroke: Tendon displacement at full transformation, in [m]. Paper: 18 mm.
        amplification: Tendon displacement per wire contraction. Paper: 2 (double).
        recovery_stress: Wire stress the austenite holds, in [Pa]. [design] 172 MPa.
        max_safe_temperature: Hottest the wire may get, in [degC]. [design] 130.

    Every default is the ``[sma]`` table of ``robots/cyj_hand0/actuation.toml``
    (:mod:`cyjplan.actuators.defaults`), read on the first construction.
    """

    wire_diameter: float = from_file("sma", "wire_diameter")
    wire_length: float = from_file("sma", "wire_length")
    wire_count: int = from_file("sma", "wire_count")
    branches: int = from_file("sma", "branches")
    density: float = from_file("sma", "density")
    specific_heat: float = from_file("sma", "specific_heat")
    thermal_conductivity: float = from_file("sma", "thermal_conductivity")
    expansion_martensite: float = from_file("sma", "expansion_martensite")
    expansion_austenite: float = from_file("sma", "expansion_austenite")
    resistance_per_length: float = from_file("sma", "resistance_per_length")
    current: float = from_file("sma", "current")
    heat_transfer_coefficient: float = from_file("sma", "heat_transfer_coefficient")
    ambient_temperature: float = from_file("sma", "ambient_temperature")
    austenite_start: float = from_file("sma", "austenite_start")
    austenite_finish: float = from_file("sma", "austenite_finish")
    martensite_start: float = from_file("sma", "martensite_start")
    martensite_finish: float = from_file("sma", "martensite_finish")
    stroke: float = from_file("sma", "stroke")
    amplification: float = from_file("sma", "amplification")
    recovery_stress: float = from_file("sma", "recovery_stress")
    max_safe_temperature: float = from_file("sma", "max_safe_temperature")

    def __post_init__(self) -> None:
        for item in fields(self):
            value = getattr(self, item.name)
            if not math.isfinite(value):
                raise InvalidInput(f"SmaParams.{item.name} must be finite, got {value!r}")
        positive = (
            "wire_diameter wire_length wire_count branches density specific_heat "
            "thermal_conductivity "
            "resistance_per_length current heat_transfer_coefficient stroke amplification "
            "recovery_stress"
        ).split()
        for name in positive:
            if getattr(self, name) <= 0:
                raise InvalidInput(f"SmaParams.{name} must be > 0, got {getattr(self, name)!r}")
        if not (
            self.martensite_finish < self.martensite_start
            and self.austenite_start < self.austenite_finish
            and self.martensite_finish < self.austenite_start
            and self.martensite_start < self.austenite_finish
        ):
            raise InvalidInput(
                "SmaParams needs Mf < Ms, As < Af, Mf < As and Ms < Af [degC], got "
                f"Mf={self.martensite_finish}, Ms={self.martensite_start}, "
                f"As={self.austenite_start}, Af={self.austenite_finish}"
            )
        if not self.ambient_temperature < self.martensite_finish:
            raise InvalidInput(
                "SmaParams.ambient_temperature must be below Mf, or the wire never cools"
            )
        if not self.austenite_finish < self.max_safe_temperature:
            raise InvalidInput("SmaParams.max_safe_temperature must be above Af")
        if self.recoverable_strain > 0.05:
            raise InvalidInput(
                f"stroke {self.stroke} m needs {self.recoverable_strain:.3%} wire strain; "
                "Ni-Ti cycles reliably only below about 5 %: lengthen the wire"
            )

    # ---- geometry and thermal constants, per wire ------------------------------------------
    @property
    def cross_section(self) -> float:
        r"""Wire cross-section :math:`\pi D^2 / 4`, in [m^2]."""
        return math.pi * self.wire_diameter**2 / 4.0

    @property
    def mass(self) -> float:
        """Mass of one wire, in [kg]."""
        return self.density * self.cross_section * self.wire_length

    @property
    def heat_capacity(self) -> float:
        """:math:`m c` of one wire, in [J/K]."""
        return self.mass * self.specific_heat

    @property
    def surface_area(self) -> float:
        r"""Convective surface :math:`\pi D L` of one wire, in [m^2]."""
        return math.pi * self.wire_diameter * self.wire_length

    @property
    def conductance(self) -> float:
        """Heat loss per kelvin :math:`h A` of one wire, in [W/K]."""
        return self.heat_transfer_coefficient * self.surface_area

    @property
    def resistance(self) -> float:
        """Electrical resistance of one wire, in [ohm]."""
        return self.resistance_per_length * self.wire_length

    @property
    def heating_power(self) -> float:
        """Joule heating :math:`I^2 R` of one wire with the relay on, in [W]."""
        return self.current**2 * self.resistance

    @property
    def voltage(self) -> float:
        """Voltage across one branch of wires in series with the relay on, in [V]."""
        return self.current * self.resistance * self.wire_count / self.branches

    @property
    def module_current(self) -> float:
        """Current the module draws with the relay on (all branches), in [A]."""
        return self.current * self.branches

    @property
    def time_constant(self) -> float:
        r"""Thermal time constant :math:`\tau = m c / (h A)`, in [s]."""
        return self.heat_capacity / self.conductance

    @property
    def biot_number(self) -> float:
        """:math:`h (D/4) / k` (dimensionless); the lumped model needs it << 0.1."""
        return self.heat_transfer_coefficient * self.wire_diameter / 4.0 / self.thermal_conductivity

    @property
    def recoverable_strain(self) -> float:
        """Wire strain recovered by full transformation (dimensionless)."""
        return self.stroke / (self.amplification * self.wire_length)

    @property
    def max_force(self) -> float:
        """Tendon tension the fully austenitic module holds, in [N]."""
        return self.wire_count * self.recovery_stress * self.cross_section / self.amplification
