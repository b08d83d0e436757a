"""Parameters a study varies, by dotted name: scenario keys or vehicle values.

A name whose first part is a vehicle section (``wheelset[3].radius``, ``motor.emf_constant``,
``body.mass``) replaces a vehicle value through the scenario's overrides; a name whose first part
is a scenario key or section (``duration``, ``train.mass``, ``rail.condition``,
``program.current_limit``) replaces that scenario value. Nothing else is a parameter.
"""

from __future__ import annotations

from ..scenario import Scenario
from ..validation import suggestion
from ..vehicle.description import SECTIONS


class ParameterError(ValueError):
    """A parameter name that names neither a scenario key nor a vehicle value."""


SCENARIO_KEYS = tuple(key for key in Scenario.model_fields if key != "overrides")
VEHICLE_SECTIONS = tuple(SECTIONS)

# Units and meaning of the scenario's keys, for the coordinates of a study's summary. Text and
# tables have no units (""). The scenario schema documents its units in prose only, so they are
# listed here; a test checks that every leaf of the schema is listed.
SCENARIO_PARAMETERS: dict[str, tuple[str, str]] = {
    "duration": ("s", "simulated time"),
    "output_interval": ("s", "sampling interval of the results"),
    "model": ("", "vehicle model"),
    "vehicle": ("", "vehicle description"),
    "drivetrain": ("", "drive-train model"),
    "description": ("", "scenario description"),
    "drivetrain_options.model": ("", "flexible drive-train description"),
    "drivetrain_options.max_frequency": ("Hz", "highest elastic drive-train mode kept"),
    "drivetrain_options.static_correction": ("1", "static correction of the dropped modes (1 = on)"),
    "drivetrain_options.backlash": ("1", "gear-mesh backlash modelled (1 = on)"),
    "drivetrain_options.mesh_stiffness_variation": ("1", "tooth-pass variation of the mesh stiffness (1 = on)"),
    "line.voltage": ("V", "line voltage at the pantograph"),
    "train.mass": ("kg", "mass of the trailing train"),
    "train.grade": ("‰", "track grade, positive uphill"),
    "train.coupler_stiffness": ("N/m", "coupler stiffness"),
    "train.coupler_damping": ("N s/m", "coupler damping"),
    "train.running_resistance.a": ("1", "train running resistance per unit weight, constant term"),
    "train.running_resistance.b": ("s/m", "train running resistance per unit weight, linear term"),
    "train.running_resistance.c": ("s^2/m^2", "train running resistance per unit weight, quadratic term"),
    "rail.condition": ("", "rail condition"),
    "rail.creep_law": ("", "creep-force law"),
    "rail.creep_options": ("", "options of the creep-force law"),
    "rail.static_friction": ("1", "static friction coefficient (Polach 2005)"),
    "rail.k_a": ("1", "reduction factor in the area of adhesion (Polach 2005)"),
    "rail.k_s": ("1", "reduction factor in the area of slip (Polach 2005)"),
    "rail.ratio_a": ("1", "ratio of limit to static friction (Polach 2005)"),
    "rail.coefficient_b": ("s/m", "exponential friction decrease rate (Polach 2005)"),
    "program.mode": ("", "travel program mode"),
    "program.positions": ("", "controller positions over time"),
    "program.field_weakening": ("1", "field-weakening steps (automatic: highest step)"),
    "program.current_limit": ("A", "notching current limit"),
    "program.final_position": ("1", "last controller position of automatic notching"),
    "program.start_time": ("s", "time of the driver's command"),
    "protection.overcurrent_trip": ("A", "overcurrent relay setting"),
    "protection.slip_relay": ("", "wheel-slip relay action"),
    "solver.rtol": ("1", "relative tolerance of the integrator"),
    "solver.max_step": ("s", "largest internal step (0 = unbounded)"),
    "solver.max_order": ("1", "highest BDF order"),
    "solver.linear_solver": ("", "linear solver of the Newton iterations"),
    "output_variables": ("", "result variables kept"),
    "curve_resistance": ("1", "curve resistance on a route's curves (1 = on)"),
    "brake.locomotive": ("1", "locomotive's own brake in use (1 = on)"),
    "brake.slide_protection": ("1", "wheel-slide protection of the locomotive (1 = on)"),
    "line.supply.substations": ("m", "chainages of the substations"),
    "line.supply.voltage": ("V", "no-load voltage of the substations"),
    "line.supply.internal_resistance": ("ohm", "internal resistance of a substation"),
    "line.supply.resistance_per_metre": ("ohm/m", "catenary and rail resistance per metre"),
    "program.brake": ("", "brake-valve levels over time"),
    "program.emergency_brake": ("s", "time of an emergency brake application"),
    "program.planned_deceleration": ("m/s^2", "deceleration of the driver's braking curves"),
    "program.response_time": ("s", "brake response time the braking curves allow for"),
    "program.power_band": ("km/h", "speed below the target at which the driver powers again"),
    "program.coast_band": ("km/h", "speed below the target at which the driver shuts off"),
    "program.brake_band": ("km/h", "speed above the target at which the driver brakes"),
    "route.name": ("", "built-in route"),
    "route.file": ("", "route file"),
    "route.elements": ("", "track elements of the route"),
    "route.speed_limits": ("", "speed limits of the route"),
    "route.speed_units": ("", "units of the route's speed limits"),
    "route.stops": ("", "timetable stops"),
    "route.start": ("m", "chainage of the locomotive's front at the start"),
    "route.description": ("", "route description"),
    "train.type": ("", "train type (running resistance and brake)"),
    "train.vehicle_mass": ("kg", "mass of one vehicle of the train"),
    "train.vehicle_length": ("m", "length of one vehicle over buffers"),
    "train.axles_per_vehicle": ("1", "axles per vehicle of the train"),
    "train.groups": ("1", "groups of vehicles the train is modelled as"),
    "train.brake.position": ("", "brake position of the train (G or P)"),
    "train.brake.material": ("", "brake material of the train (cast-iron or disc)"),
    "train.brake.force_ratio": ("1", "block force at full pressure over the train's weight"),
    "train.brake.blocks_per_vehicle": ("1", "brake blocks per vehicle"),
    "train.brake.pad_friction": ("1", "friction coefficient of disc pads"),
    "train.brake.friction_radius_ratio": ("1", "disc friction radius over wheel radius"),
    "start.speed": ("m/s", "speed of locomotive and train at the start"),
    "start.hold_speed": ("1", "speed held constant (1 = on)"),
    "start.position": ("m", "arc length of the carbody centre at the start"),
    "track.gauge": ("m", "nominal track gauge"),
    "track.rail_centre_distance": ("m", "distance between the rails' centres"),
    "track.start": ("m", "chainage of the track's start"),
    "track.heading": ("rad", "heading of the track's start"),
    "track.max_cant": ("m", "largest cant accepted"),
    "track.elements": ("", "alignment elements of the track"),
    "track.irregularities.spectrum": ("", "irregularity spectrum"),
    "track.irregularities.seed": ("1", "seed of the synthesised irregularities"),
    "track.irregularities.wavelengths": ("m", "wavelength band of the irregularities"),
    "track.irregularities.step": ("m", "sample spacing of the irregularities"),
    "track.irregularities.start": ("m", "chainage of the first irregularity sample"),
    "track.irregularities.length": ("m", "length of the irregularity record"),
    "track.irregularities.file": ("", "measured irregularity file"),
}


def split_name(name: str) -> tuple[str, str]:
    """('vehicle' | 'scenario', first part) of a dotted parameter name; ParameterError if neither."""
    if not isinstance(name, str) or not name.strip():
        raise ParameterError(f"parameter {name!r}: give a dotted name such as 'train.mass' or "
                             f"'wheelset[3].radius'")
    first = name.split(".", 1)[0]
    section = first.split("[", 1)[0]
    if section in SECTIONS:
        if "." not in name:
            raise ParameterError(f"parameter '{name}': name a value of the vehicle section "
                                 f"'{section}', e.g. '{section}.{next(iter(SECTIONS[section][1]))}'")
        return "vehicle", section
    if first in SCENARIO_KEYS:
        if "[" in name:
            raise ParameterError(f"parameter '{name}': scenario keys take no [index]; vary the whole "
                                 f"value (e.g. a list) instead")
        return "scenario", first
    if first == "overrides":
        raise ParameterError(f"parameter '{name}': give a vehicle value by its own name, e.g. "
                             f"'wheelset[3].radius' or 'body.mass', not through 'overrides'")
    known = SCENARIO_KEYS + VEHICLE_SECTIONS
    raise ParameterError(
        f"parameter '{name}': '{first}' is neither a scenario key nor a vehicle section"
        f"{suggestion(section, known)} (scenario: {', '.join(SCENARIO_KEYS)}; vehicle: "
        f"{', '.join(VEHICLE_SECTIONS)})")


def units_and_meaning(name: str) -> tuple[str, str]:
    """(units, long name) of a parameter: the vehicle schema's, or the scenario table's."""
    kind, section = split_name(name)
    if kind == "vehicle":
        key = name.split(".", 1)[1]
        spec = SECTIONS[section][1].get(key)
        if spec is None:
            return "", name
        instance = name.split(".", 1)[0]
        where = f" ({instance})" if "[" in instance else ""
        return spec.units, spec.description + where
    return SCENARIO_PARAMETERS.get(name, ("", name))


def set_scenario_value(data: dict, name: str, value) -> None:
    """Replace the scenario value at a dotted name in ``data`` (tables created as needed)."""
    parts = name.split(".")
    table = data
    for depth, part in enumerate(parts[:-1]):
        inner = table.get(part)
        if inner is None:
            inner = table[part] = {}
        elif not isinstance(inner, dict):
            raise ParameterError(f"parameter '{name}': '{'.'.join(parts[:depth + 1])}' is a value, not a "
                                 f"table of keys")
        table = inner
    table[parts[-1]] = value
