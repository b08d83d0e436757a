"""Component kind ``rolling_contact``: one wheel on its rail, longitudinal transient creep.

The tangential contact deformation is a state, as the transient creepage ξ
(:mod:`locodyn.contact.transient_creep`): well posed at standstill, the steady creep law when
rolling, with any creep law of the contact library by id. The contact ellipse scales with the
normal force as Hertz gives at a fixed geometry, a, b ∝ N^(1/3), from a reference ellipse at a
reference load (DESIGN §4.4).
"""

from numba import njit

from ..contact.creep import SETTINGS_SIZE
from ..contact.transient_creep import in_macro_slip, longitudinal_contact
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns

PARAMETERS = (
    Parameter("reference_load", "N", "normal force of the reference ellipse"),
    Parameter("reference_a", "m", "semi-axis along the rolling direction at the reference load"),
    Parameter("reference_b", "m", "lateral semi-axis at the reference load"),
    Parameter("c11", "1", "Kalker coefficient C11 at a/b"),
    Parameter("c22", "1", "Kalker coefficient C22 at a/b"),
    Parameter("c23", "1", "Kalker coefficient C23 at a/b"),
    Parameter("shear_modulus", "Pa", "combined shear modulus of wheel and rail"),
    Parameter("relaxation_factor", "1", "relaxation length over √(ab)"),
    Parameter("damping_time", "s", "Kelvin-Voigt time of the tangential deformation"),
    Parameter("static_friction", "1", "friction coefficient μ0 (Polach 2005: at zero slip)"),
    Parameter("creep_law", "1", "id of the creep law (locodyn.contact.CREEP_LAWS)"),
    Parameter("wheel_radius", "m", "rolling radius, for the traction torque"),
) + tuple(Parameter(f"creep_setting_{k}", "1", "creep law settings (contact.creep.creep_settings)")
          for k in range(SETTINGS_SIZE))
STATES = (State("creepage", "1", 1e-2, "transient longitudinal creepage ξ"),)
PORTS = (
    Port("wheel_speed", "m/s", "in", "circumferential speed ω r of the wheel"),
    Port("vehicle_speed", "m/s", "in", "speed of the vehicle"),
    Port("normal_force", "N", "in", "normal force"),
    Port("force", "N", "out", "longitudinal creep force on the wheel (forward positive)"),
    Port("slip_velocity", "m/s", "out", "slip velocity ω r − v"),
    Port("friction", "1", "out", "friction coefficient at the slip velocity"),
    Port("semi_axis_a", "m", "out", "contact semi-axis along the rolling direction"),
    Port("semi_axis_b", "m", "out", "lateral contact semi-axis"),
    Port("traction_torque", "N m", "out", "force times rolling radius"),
    Port("macro_slip", "1", "out", "1 in macro-slip (beyond full slip or past the adhesion maximum)"),
    Port("rail_force", "N", "add", "into the vehicle's rail force"),
    Port("slip_loss", "W", "add", "power dissipated by the slip, force times slip velocity",
         optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Creep force and creepage rate of every contact at its normal force."""
    for i in range(p.shape[0]):
        load = s[l[i, L.normal_force]]
        scale = (max(load, 0.0) / p[i, P.reference_load]) ** (1.0 / 3.0)
        a = p[i, P.reference_a] * scale
        b = p[i, P.reference_b] * scale
        settings = p[i, P.creep_setting_0:P.creep_setting_0 + SETTINGS_SIZE]
        force, rate, slip, friction = longitudinal_contact(
            s[l[i, L.wheel_speed]], s[l[i, L.vehicle_speed]], y[x[i]], load, a, b,
            p[i, P.shear_modulus], p[i, P.c11], p[i, P.c22], p[i, P.c23], p[i, P.relaxation_factor],
            p[i, P.damping_time], p[i, P.static_friction], int(p[i, P.creep_law]), settings,
        )
        dydt[x[i]] = rate
        s[l[i, L.force]] = force
        s[l[i, L.slip_velocity]] = slip
        s[l[i, L.friction]] = friction
        s[l[i, L.semi_axis_a]] = a
        s[l[i, L.semi_axis_b]] = b
        s[l[i, L.traction_torque]] = force * p[i, P.wheel_radius]
        s[l[i, L.rail_force]] += force
        s[l[i, L.slip_loss]] += force * slip


@njit(cache=True)
def macro_slip(t, y, dydt, s, p, l, x, d):
    """Flag each contact on the falling side of its characteristic (for the results)."""
    for i in range(p.shape[0]):
        settings = p[i, P.creep_setting_0:P.creep_setting_0 + SETTINGS_SIZE]
        falling = in_macro_slip(
            y[x[i]], s[l[i, L.slip_velocity]], s[l[i, L.vehicle_speed]], s[l[i, L.normal_force]],
            s[l[i, L.semi_axis_a]], s[l[i, L.semi_axis_b]], p[i, P.shear_modulus],
            p[i, P.c11], p[i, P.c22], p[i, P.c23], p[i, P.static_friction], int(p[i, P.creep_law]),
            settings,
        )
        s[l[i, L.macro_slip]] = 1.0 if falling else 0.0


KIND = Kind(
    name="rolling_contact",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    stages=(
        Stage("forces", forces, reads=("wheel_speed", "vehicle_speed", "normal_force"),
              writes=("force", "slip_velocity", "friction", "semi_axis_a", "semi_axis_b",
                      "traction_torque", "rail_force", "slip_loss")),
        Stage("macro_slip", macro_slip,
              reads=("slip_velocity", "vehicle_speed", "normal_force", "semi_axis_a", "semi_axis_b"),
              writes=("macro_slip",), role="output"),
    ),
    outputs=(
        Output("creepage_longitudinal", "creepage", "1", "longitudinal creepage (negative in traction)"),
        Output("slip_velocity", "slip_velocity", "m/s",
               "slip velocity of the wheel on the rail (positive in traction)"),
        Output("friction_coefficient", "friction", "1", "friction coefficient at the slip velocity"),
        Output("contact_force_normal", "normal_force", "N", "wheel-rail normal force"),
        Output("contact_force_longitudinal", "force", "N",
               "longitudinal creep force on the wheel (positive forward)"),
        Output("contact_semi_axis_a", "semi_axis_a", "m", "contact ellipse semi-axis along the rolling direction"),
        Output("contact_semi_axis_b", "semi_axis_b", "m", "contact ellipse lateral semi-axis"),
        Output("traction_torque", "traction_torque", "N m", "contact longitudinal force times rolling radius"),
        Output("macro_slip", "macro_slip", "1",
               "contact in macro-slip: beyond full slip or past the adhesion maximum (1) or not (0)"),
    ),
)
