"""The main controller's discrete logic (traction/controller.py), step by step without a circuit.

Contactor delays of the EU07 (reference eu07.md, MSZ): first step 0.5 s after the command, then
0.26 s per step up, 0.05 s per step down.
"""

import math

import pytest

from locodyn.traction.controller import AutomaticPlan, ContactorDelays, Controller, TablePlan

DELAYS = ContactorDelays(first=0.5, step=0.26, down=0.05)


def test_table_program_holds_each_entry_from_its_time():
    plan = TablePlan(positions=((0.0, 0), (1.0, 5), (3.0, 28)), field_weakening=((4.0, 2),))
    controller = Controller(plan, DELAYS)
    assert (controller.position, controller.weakening) == (0, 0)
    assert controller.next_time(0.0) == 1.0
    controller.at_time(1.0, largest_current=0.0)
    assert controller.position == 5
    assert controller.next_time(1.0) == 3.0
    controller.at_time(4.0, largest_current=0.0)
    assert (controller.position, controller.weakening) == (28, 2)
    assert controller.next_time(4.0) == math.inf


def test_automatic_notching_waits_for_the_delays_and_the_current():
    controller = Controller(AutomaticPlan(current_limit=480.0, final_position=3, start_time=0.5), DELAYS)
    assert controller.next_time(0.0) == pytest.approx(1.0)  # start 0.5 s + first delay 0.5 s
    controller.at_time(1.0, largest_current=0.0)
    assert controller.position == 1
    assert controller.next_time(1.0) == pytest.approx(1.26)
    controller.at_time(1.26, largest_current=500.0)  # above the limit: the step waits
    assert controller.position == 1 and controller.notch_armed
    assert controller.next_time(1.26) == math.inf  # now the current relay decides
    controller.current_fell_below_limit(1.4)
    assert controller.position == 2 and not controller.notch_armed
    controller.at_time(1.66, largest_current=100.0)
    assert controller.position == 3
    controller.at_time(1.92, largest_current=100.0)  # final position reached: no further step
    assert controller.position == 3


def test_field_weakening_follows_the_final_position():
    controller = Controller(AutomaticPlan(current_limit=480.0, final_position=1, field_weakening=2), DELAYS)
    for t in (0.5, 0.76, 1.02, 1.28):
        controller.at_time(t, largest_current=0.0)
    assert (controller.position, controller.weakening) == (1, 2)


def test_the_slip_relay_steps_down_until_it_drops_out():
    controller = Controller(AutomaticPlan(current_limit=480.0, final_position=5), DELAYS)
    for t in (0.5, 0.76, 1.02, 1.28):
        controller.at_time(t, largest_current=0.0)
    assert controller.position == 4
    controller.slip_detected(1.3)
    assert controller.position == 3  # one step down at once
    assert controller.next_time(1.3) == pytest.approx(1.35)
    controller.at_time(1.35, largest_current=0.0)
    assert controller.position == 2  # and one per down delay while the relay is picked up
    controller.slip_ended(1.37)
    assert controller.next_time(1.37) == pytest.approx(1.63)  # notching resumes a step delay later
    controller.at_time(controller.next_time(1.37), largest_current=0.0)
    assert controller.position == 3


def test_a_trip_opens_the_breaker_for_good():
    controller = Controller(AutomaticPlan(current_limit=480.0, final_position=5), DELAYS)
    controller.at_time(0.5, largest_current=0.0)
    controller.trip(0.7, current=612.0)
    assert (controller.position, controller.weakening, controller.breaker_closed) == (0, 0, False)
    assert controller.next_time(0.7) == math.inf
    assert "overcurrent relay tripped at 612 A" in controller.log[-1][1]
    controller.at_time(1.0, largest_current=0.0)
    assert controller.position == 0


# --- a driver's plan: power and shut-off on command, stepping back for a high current ------------

from locodyn.traction.controller import DriverPlan  # noqa: E402


def test_a_driver_plan_waits_for_the_command_then_notches_up():
    controller = Controller(DriverPlan(current_limit=480.0, final_position=3), DELAYS)
    assert controller.next_time(0.0) == math.inf and controller.position == 0
    controller.command_power(2.0)
    assert controller.next_time(2.0) == pytest.approx(2.5)  # the first-step delay
    for t in (2.5, 2.76, 3.02):
        controller.at_time(t, largest_current=0.0)
    assert controller.position == 3


def test_shut_off_returns_to_zero_one_contactor_step_per_down_delay():
    controller = Controller(DriverPlan(current_limit=480.0, final_position=2, field_weakening=1), DELAYS)
    controller.command_power(0.0)
    for t in (0.5, 0.76, 1.02):
        controller.at_time(t, largest_current=0.0)
    assert (controller.position, controller.weakening) == (2, 1)
    controller.command_off(2.0)
    assert (controller.position, controller.weakening) == (2, 0)  # field weakening first, at once
    assert controller.next_time(2.0) == pytest.approx(2.05)
    controller.at_time(2.05, largest_current=0.0)
    controller.at_time(2.10, largest_current=0.0)
    assert controller.position == 0 and controller.next_time(2.1) == math.inf


def test_a_table_program_shut_off_for_braking_stays_off():
    plan = TablePlan(positions=((0.0, 5), (10.0, 10)))
    controller = Controller(plan, DELAYS)
    controller.command_off(1.0)
    for k in range(1, 5):
        controller.at_time(1.0 + 0.05 * k, largest_current=0.0)
    assert controller.position == 0
    assert controller.next_time(2.0) == math.inf  # the table's entry at 10 s no longer acts


def test_a_high_current_steps_back_and_notching_waits():
    controller = Controller(DriverPlan(current_limit=480.0, final_position=1, field_weakening=2), DELAYS)
    controller.command_power(0.0)
    for t in (0.5, 0.76, 1.02):
        controller.at_time(t, largest_current=0.0)
    assert controller.step_back_armed and controller.weakening == 2
    controller.current_too_high(5.0)
    assert controller.weakening == 1
    assert controller.next_time(5.0) == pytest.approx(25.0)  # BACK_OFF_TIME
