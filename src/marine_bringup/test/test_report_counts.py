"""The run report's counts and fault timing from plain values (report.py, no bag)."""

from types import SimpleNamespace

from marine_bringup.analysis.report import count_metrics, summary_table, taken_out_after
from marine_common.ros.conversions import ns_to_stamp
from marine_common.ros.health import FINAL_KEY
from marine_common.ros.topics import LOOP_TOPICS


def _capacity(t_s: float, *in_use: str):
    return (0, SimpleNamespace(header=SimpleNamespace(stamp=ns_to_stamp(round(t_s * 1e9))), thrusters_in_use=in_use))


FINAL = {FINAL_KEY: "true"}


def test_a_loop_topic_whose_publisher_sent_no_count_is_not_known_rather_than_left_out():
    recorded = {t: 500 for t in LOOP_TOPICS} | {"/allocation_status": 304, "/thruster_setpoints": 304}
    diagnostics = {
        "/marine_sim": {"published./clock": "500", "published./odom": "500", "published./applied_wrench": "500"}
        | FINAL,
        "/ship_controller": {"published./tau": "500", "published./controller_state": "500"} | FINAL,
    }  # the allocator's counts never reached the bag
    lost = count_metrics(recorded, diagnostics, damaged=False)["messages_lost"]
    assert set(lost) == set(LOOP_TOPICS)
    assert lost["/allocation_status"] is None and lost["/thruster_setpoints"] is None
    assert lost["/odom"] == 0
    line = next(x for x in summary_table({"messages_lost": lost}).splitlines() if x.startswith("messages lost"))
    assert "not known for /allocation_status, /thruster_setpoints" in line and line.startswith("messages lost: none")
    assert count_metrics(recorded, diagnostics, damaged=True)["messages_lost"] is None


def test_the_counts_of_a_node_that_never_sent_its_final_ones_give_no_loss():
    # A killed controller: its last count (at 2.7 s) predates 170 of the messages the bag has; the
    # loss is not known (it was -169 before).
    recorded = {t: 441 for t in LOOP_TOPICS}
    diagnostics = {
        "/marine_sim": {"published./clock": "441", "published./odom": "441", "published./applied_wrench": "441"}
        | FINAL,
        "/ship_controller": {"published./tau": "272", "published./controller_state": "272"},
        "/thrust_allocator": {"published./allocation_status": "445", "published./thruster_setpoints": "445"} | FINAL,
    }
    lost = count_metrics(recorded, diagnostics, damaged=False)["messages_lost"]
    assert lost["/tau"] is None and lost["/controller_state"] is None
    assert lost["/odom"] == 0 and lost["/thruster_setpoints"] == 4


def test_taken_out_after_reads_the_capacity_in_force():
    whole, without = ("tunnel", "main_port"), ("main_port",)
    announced = [_capacity(0.0, *whole), _capacity(3.0, *without)]
    assert taken_out_after(announced, 3.0, "tunnel") == 0.0  # out at the step of the fault
    assert taken_out_after([_capacity(0.0, *whole), _capacity(3.11, *without)], 3.0, "tunnel") == 0.11
    assert taken_out_after([_capacity(0.0, *without)], 3.0, "tunnel") == 0.0  # out before the fault
    assert taken_out_after([_capacity(0.0, *whole)], 3.0, "tunnel") is None  # never out
    # out before, back in before the fault, out again after it
    back = [_capacity(0.0, *without), _capacity(1.0, *whole), _capacity(3.5, *without)]
    assert taken_out_after(back, 3.0, "tunnel") == 0.5
