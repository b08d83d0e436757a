"""Ports and outputs every drive kind shares, so any drive plugs into motors, contacts and relays."""

from ..constants import SIDES
from .base import Output, Port

SIDE_DIMS = (("side", SIDES),)

DRIVE_PORTS = (
    Port("motor_torque", "N m", "in", "electromagnetic torque on the rotor"),
    Port("contact_force", "N", "in", "longitudinal contact force on each wheel (forward positive)",
         count=2),
    Port("brake_torque", "N m", "in", "friction brake torque on the wheelset, opposing its rotation "
         "when positive", optional=True),
    Port("motor_speed", "rad/s", "out", "rotor angular speed"),
    Port("motor_speed_rigid", "rad/s", "out",
         "rotor speed of the drive's rigid rotation (what the relays see)"),
    Port("wheel_speed", "m/s", "out", "circumferential speed ω r of each wheel", count=2),
    Port("wheel_angular_speed", "rad/s", "out", "angular speed of each wheel", count=2),
    Port("wheelset_angular_speed", "rad/s", "out", "mean angular speed of the wheels"),
    Port("pinion_torque", "N m", "out", "torque transmitted by the pinion"),
    Port("gear_mesh_torque", "N m", "out", "torque between pinion and gear, on the gear side"),
    Port("gear_loss", "W", "add", "power lost in the drive", optional=True),
    Port("reaction_moment", "N m", "add", "reaction of the gear torque on the body carrying the "
         "motor, about its y axis (3-D model)", optional=True),
    Port("kinetic_energy", "J", "add", "kinetic energy of the rotating parts", optional=True),
)

DRIVE_OUTPUTS = (
    Output("wheelset_angular_speed", "wheelset_angular_speed", "rad/s",
           "wheelset angular speed (mean of its wheels)"),
    Output("wheel_angular_speed", "wheel_angular_speed", "rad/s", "wheel angular speed", SIDE_DIMS),
    Output("gear_mesh_torque", "gear_mesh_torque", "N m",
           "torque between pinion and gear, on the gear side"),
    Output("pinion_torque", "pinion_torque", "N m", "torque transmitted by the pinion"),
)
