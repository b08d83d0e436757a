"""Operating a train over a line: routes (alignment, speed limits, timetable stops) and the driver.

A route is the track's alignment (:mod:`locodyn.track`: grade and curvature against chainage) with
the speed limits and stops a service runs to (:mod:`.route`); the driver (:mod:`.driver`) decides,
from the speed, the position and the route ahead, when to notch up, hold, coast and brake.
"""

from .driver import Driver, DriverAction, DriverSettings
from .route import Route, RouteDescription, RouteError, builtin_routes, load_route, read_route_csv

__all__ = ["Driver", "DriverAction", "DriverSettings", "Route", "RouteDescription", "RouteError",
           "builtin_routes", "load_route", "read_route_csv"]
