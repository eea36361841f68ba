"""The recorder's events from the nodes' /diagnostics: each told once, when it changes."""

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

from marine_bringup.nodes.status_events import StatusEvents
from marine_common.ros.health import ALARM_PREFIX, FINAL_KEY
from marine_common.ros.publisher_watch import FOREIGN_KEY


def status(node: str, **values: str) -> DiagnosticStatus:
    return DiagnosticStatus(hardware_id=node, values=[KeyValue(key=k, value=v) for k, v in values.items()])


def test_an_alarm_is_told_when_it_comes_and_when_it_goes_not_in_between():
    told = []
    events = StatusEvents(lambda event, **fields: told.append((event, fields)), set())
    gap = {f"{ALARM_PREFIX}plan_not_delivered": "gap 1.2 N"}
    events.take([status("thrust_allocator", **gap)], 1.0)
    events.take([status("thrust_allocator", **gap)], 2.0)
    events.take([status("thrust_allocator")], 3.0)
    assert told == [
        ("alarms", {"node": "thrust_allocator", "t": 1.0, "alarms": {"plan_not_delivered": "gap 1.2 N"}}),
        ("alarms", {"node": "thrust_allocator", "t": 3.0, "alarms": {}}),
    ]


def test_strangers_once_per_change_and_a_final_count_each_time():
    told = []
    events = StatusEvents(lambda event, **fields: told.append(event), set())
    events.take([status("marine_sim", **{FOREIGN_KEY: "/x"}), status("ship_controller")], 1.0)
    events.take([status("marine_sim", **{FOREIGN_KEY: "/x", FINAL_KEY: "true"})], 2.0)
    events.take([status("marine_sim", **{FOREIGN_KEY: "/x, /y"})], 3.0)
    assert told == ["foreign_publishers", "final", "foreign_publishers"]
