"""Friction brakes of rail vehicles: block and pad friction, brake-cylinder pressure, brake force.

The UIC automatic air brake (UIC 540): the driver's brake valve lowers the brake-pipe pressure;
the drop travels along the train at the propagation speed, and each vehicle's distributor fills
its brake cylinders towards the pressure the drop commands, within the application time of its
brake position (G for goods, P for passenger trains), and empties them within the release time.
The cylinder pressure is modelled as a first-order lag towards its target, with the time constant
that reaches 95 % of a full application within the application time; the block (or pad) normal
force is proportional to the cylinder pressure. Cast-iron blocks follow Karwatzki's friction
formula, disc pads a constant friction coefficient.
"""

import math

from numba import njit

from ..constants import STANDARD_GRAVITY

CAST_IRON = 0
"""Material id: cast-iron (P10) blocks on the tread, Karwatzki's friction."""
DISC = 1
"""Material id: disc brake pads, constant friction coefficient."""
MATERIALS = {"cast-iron": CAST_IRON, "disc": DISC}

RELEASED_PRESSURE = 0.4e5
"""[Pa] UIC 540: a brake counts as released when its cylinder pressure is below 0.4 bar."""
APPLIED_FRACTION = 0.95
"""UIC 540: the application time ends when the cylinder has 95 % of its final pressure."""


@njit(cache=True)
def karwatzki_friction(block_force, sliding_speed):
    """Friction coefficient [1] of a cast-iron (P10) block on the tread.

    Karwatzki's formula,

    .. math:: \\mu = 0.6 \\, \\frac{16 K + 100}{80 K + 100} \\, \\frac{V + 100}{5 V + 100}

    with the block force K in tonnes-force and the sliding speed V in km/h (quoted in
    MaSzyna's friction unit, class TP10, with K ≈ N/10 kN). block_force [N] per block,
    sliding_speed [m/s] of the tread under the block (either sign).
    """
    tonnes = max(block_force, 0.0) / (1000.0 * STANDARD_GRAVITY)
    kmh = abs(sliding_speed) * 3.6
    return 0.6 * (16.0 * tonnes + 100.0) / (80.0 * tonnes + 100.0) * (kmh + 100.0) / (5.0 * kmh + 100.0)


@njit(cache=True)
def brake_friction(material, block_force, sliding_speed, pad_friction):
    """Friction coefficient [1] of a block (``CAST_IRON``) or disc pad (``DISC``: pad_friction)."""
    if int(material) == CAST_IRON:
        return karwatzki_friction(block_force, sliding_speed)
    return pad_friction


@njit(cache=True)
def brake_force(normal_force, blocks, material, pad_friction, radius_ratio, sliding_speed,
                creep_speed):
    """Retarding force [N] at the friction radius, opposing the sliding (either direction).

    normal_force [N]: the sum of the block (pad) forces; blocks [1] share it (Karwatzki's friction
    depends on the force per block); radius_ratio [1]: friction radius over wheel radius (1 for
    blocks on the tread), so the result is the force at the wheel's rim; sliding_speed [m/s] of
    the tread (block brakes) or of the wheel rim (disc brakes); below creep_speed [m/s] the force
    fades as tanh(v/v_c), a stiff but finite static friction.
    """
    if normal_force <= 0.0:
        return 0.0
    mu = brake_friction(material, normal_force / max(blocks, 1.0), sliding_speed, pad_friction)
    return mu * normal_force * radius_ratio * math.tanh(sliding_speed / creep_speed)


@njit(cache=True)
def cylinder_pressure_rate(pressure, target, time_constant):
    """dp/dt [Pa/s] of a brake cylinder filling or emptying towards target [Pa] with τ [s]."""
    return (target - pressure) / time_constant


def application_time_constant(application_time):
    """τ [s] of the first-order lag that reaches 95 % of the target in application_time [s]."""
    return application_time / -math.log(1.0 - APPLIED_FRACTION)


def release_time_constant(release_time, maximum_pressure):
    """τ [s] that empties a cylinder from maximum_pressure [Pa] to 0.4 bar in release_time [s]."""
    return release_time / math.log(maximum_pressure / RELEASED_PRESSURE)


def braking_distance(speed, target_speed, deceleration, response_time):
    """Distance [m] to slow from speed to target_speed [m/s]: the response time [s] at the
    initial speed, then a constant deceleration [m/s²] (the driver's braking curve)."""
    if speed <= target_speed:
        return 0.0
    return speed * response_time + (speed * speed - target_speed * target_speed) / (2.0 * deceleration)
