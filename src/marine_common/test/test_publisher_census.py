"""The census of a topic's publishers against the registry (publisher_census.py)."""

from __future__ import annotations

from marine_common.publisher_census import UNNAMED, UNNAMED_GRACE_S, PublisherCensus, qualified

TAU = "/tau"


def census(allowed=()):
    return PublisherCensus({TAU: ("ship_controller",)}, allowed)


def test_the_registry_publisher_is_no_stranger():
    c = census()
    assert c.count(TAU, [("/ship_controller", b"a")], 0.0) == []
    assert c.count(TAU, [("/ship_controller", b"a")], 1.0) == []
    assert c.strangers == [] and c.describe() == ""


def test_a_stranger_is_found_once_and_stays_counted_after_it_leaves():
    c = census()
    found = c.count(TAU, [("/ship_controller", b"a"), ("/intruder", b"b")], 0.0)
    assert [(s.node, s.duplicate) for s in found] == [("/intruder", False)]
    assert c.count(TAU, [("/ship_controller", b"a"), ("/intruder", b"b")], 0.3) == []  # reported once
    assert c.count(TAU, [("/ship_controller", b"a")], 0.6) == []
    assert c.describe() == "/intruder on /tau"


def test_a_stranger_under_a_graph_nodes_name_is_found_by_counting():
    c = census()
    assert c.count(TAU, [("/ship_controller", b"a")], 0.0) == []
    found = c.count(TAU, [("/ship_controller", b"a"), ("/ship_controller", b"b")], 0.3)
    assert len(found) == 1 and found[0].duplicate and found[0].gid == b"b".hex()
    assert "graph node's name" in c.describe()


def test_two_at_once_under_the_same_name_one_is_a_stranger():
    found = census().count(TAU, [("/ship_controller", b"a"), ("/ship_controller", b"b")], 0.0)
    assert len(found) == 1


def test_a_graph_nodes_name_in_another_namespace_is_a_stranger():
    found = census().count(TAU, [("/ship_controller", b"a"), (qualified("ship_controller", "/other"), b"b")], 0.0)
    assert [s.node for s in found] == ["/other/ship_controller"]


def test_an_allowed_second_source_is_no_stranger_under_either_spelling():
    for name in ("joystick", "/joystick"):
        c = census(allowed=[name])
        assert c.count(TAU, [("/ship_controller", b"a"), ("/joystick", b"j"), ("/joystick", b"k")], 0.0) == []


def test_an_endpoint_without_a_node_name_waits_for_it_then_counts():
    c = census()
    endpoints = [("/ship_controller", b"a"), (UNNAMED, b"u")]
    assert c.count(TAU, endpoints, 0.0) == []
    assert c.count(TAU, endpoints, UNNAMED_GRACE_S / 2) == []
    found = c.count(TAU, endpoints, UNNAMED_GRACE_S)
    assert [s.node for s in found] == [UNNAMED]


def test_an_endpoint_named_within_the_grace_is_counted_by_its_name():
    c = census()
    assert c.count(TAU, [(UNNAMED, b"a")], 0.0) == []  # the graph's own, not yet named
    assert c.count(TAU, [("/ship_controller", b"a")], 0.1) == []
    found = c.count(TAU, [("/ship_controller", b"a"), ("/ship_controller", b"b")], 0.2)
    assert [s.gid for s in found] == [b"b".hex()]


def test_qualified_names():
    assert qualified("a") == "/a" and qualified("a", "/ns") == "/ns/a" and qualified("/x/a", "/ns") == "/x/a"


def test_the_descriptions_read_as_the_summary_shows_them():
    c = census()
    c.count(TAU, [("/ship_controller", b"a"), ("/ship_controller", b"b"), ("/intruder", b"c")], 0.0)
    assert c.describe() == (
        "/ship_controller on /tau (a second publisher under a graph node's name); /intruder on /tau"
    )
    assert qualified("a", "/ns/") == "/ns/a" and qualified("a", "/boX") == "/boX/a"


def test_the_grace_of_each_unnamed_endpoint_runs_from_when_it_was_first_seen():
    c = census()
    start = 100.0
    assert c.count(TAU, [(UNNAMED, b"u")], start) == []
    assert c.count(TAU, [(UNNAMED, b"u"), (UNNAMED, b"v")], start + UNNAMED_GRACE_S * 0.8) == []
    found = c.count(TAU, [(UNNAMED, b"u"), (UNNAMED, b"v")], start + UNNAMED_GRACE_S)
    assert [s.gid for s in found] == [b"u".hex()]  # v is still within its own grace


def test_a_waiting_or_allowed_endpoint_does_not_hide_a_stranger_after_it():
    c = census(allowed=["joystick"])
    endpoints = [(UNNAMED, b"u"), ("/joystick", b"j"), ("/ship_controller", b"a"), ("/intruder", b"i")]
    assert [s.node for s in c.count(TAU, endpoints, 0.0)] == ["/intruder"]
    assert c.second_sources == [(TAU, "/joystick")]


def test_an_allowed_graph_name_is_no_second_source():
    c = census(allowed=["ship_controller"])
    assert c.count(TAU, [("/ship_controller", b"a"), ("/ship_controller", b"b")], 0.0) == []
    assert c.second_sources == []


def test_a_name_the_registry_gives_two_publishers_has_two_before_a_stranger():
    c = PublisherCensus({TAU: ("helm", "helm")})
    assert c.count(TAU, [("/helm", b"a"), ("/helm", b"b")], 0.0) == []
    assert [s.gid for s in c.count(TAU, [("/helm", b"a"), ("/helm", b"b"), ("/helm", b"c")], 0.1)] == [b"c".hex()]
