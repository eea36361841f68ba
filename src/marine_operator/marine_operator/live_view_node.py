"""live_view node: a Foxglove WebSocket server of the running graph (``marine_operator/live_view``).

Subscribes raw to each served topic on a reader node that no executor
spins: the view's pump takes from those readers in batches, in its own
thread, and sends (``live_view/feed.py``), so no executor callback does the
view's work and a fast lockstep run costs no wake-up per message. The
per-step topics are taken best effort, so the graph's writers never wait
for this reader; latched topics with their own QoS, so a view that starts
late still has them. Without ``--pilot`` it publishes nothing into the
graph; with it, the pilot path (``live_view/pilot_gate.py``) and the console
page's server (``live_view/console_site.py``) start beside the view.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

from geometry_msgs.msg import Twist
from rcl_interfaces.msg import Parameter as RosParameter
from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message

from marine_common.ros.graph_nodes import LOOP_NODES
from marine_common.ros.parameters import (
    ConfigurationError,
    ParameterSet,
    boolean,
    integer,
    positive,
    spec_maker,
    text,
    vector,
)
from marine_common.ros.runtime import main_exit, wall_timer
from marine_common.ros.topics import BY_NAME, CLOCK, PILOT_COMMAND, message_class
from marine_common.vessel import VesselError, load_vessel_file
from marine_msgs.srv import SetMode
from marine_operator.live_view.config import LiveViewConfig
from marine_operator.live_view.console_site import ConsoleSite
from marine_operator.live_view.feed import LivePump, ViewFeed
from marine_operator.live_view.pilot_gate import NodeParameters, PilotGate
from marine_operator.live_view.pilot_relay import SET_MODE
from marine_operator.live_view.server import LOOPBACK, ServedTopic, ViewServer, served_topic, url_host
from marine_operator.live_view.vessel_scene import VesselScene

spec = spec_maker(LiveViewConfig)  # a parameter's default and description: from the config
SPECS = [
    spec("host", text(), read_only=True),
    spec("port", integer(0, 65535), read_only=True),
    spec("topics", vector(None, text()), read_only=True),
    spec("vessel_file", text(), read_only=True),
    spec("view_rate_hz", positive(), read_only=True),
    spec("reader_depth", integer(1), read_only=True),
    spec("message_backlog", integer(1), read_only=True),
    spec("accept_pilot", boolean(), read_only=True),
    spec("console_port", integer(0, 65535), read_only=True),
    spec("pilot_token", text(), read_only=True),
]
SERVICE_WAIT_S = 2.0  # wall s a client's call (set_mode, parameters) waits for the node's reply
REPORT_PERIOD_S = 10.0  # wall s between the log lines of what was sent


def served_topics(entries: list[str]) -> list[tuple[ServedTopic, type]]:
    """'/topic:pkg/msg/Type' entries -> (ServedTopic, message class); ConfigurationError names a bad one."""
    served = []
    for entry in entries:
        topic, _, msgtype = entry.partition(":")
        if not topic.startswith("/") or msgtype.count("/") != 2:
            raise ConfigurationError(f"topics: expected '/topic:pkg/msg/Type', got {entry!r}")
        try:
            served.append((served_topic(topic, msgtype), message_class(msgtype)))
        except (AttributeError, ImportError, ValueError) as exc:
            raise ConfigurationError(f"topics: unknown type {msgtype!r} ({exc})") from None
    return served


class LiveViewNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("live_view", **kwargs)
        self.params = p = ParameterSet(self, SPECS)
        served = served_topics(p["topics"])
        topics = [topic for topic, _ in served]
        try:
            vessel = load_vessel_file(p["vessel_file"])
        except (OSError, VesselError) as exc:
            raise ConfigurationError(f"vessel_file: {exc}") from None
        if p["host"] not in LOOPBACK:
            if p["accept_pilot"]:
                raise ConfigurationError(f"pilot: the view must listen on loopback, not {p['host']}")
            self.get_logger().warning(
                f"the live view listens on {p['host']}: anyone who can reach that address sees the run"
            )
        self.pilot = pilot = self._pilot_gate() if p["accept_pilot"] else None
        try:
            self.server = ViewServer(
                topics,
                VesselScene(vessel.thruster_names, vessel.positions_m),
                p["host"],
                p["port"],
                p["message_backlog"],
                pilot=pilot,
            )
        except Exception as exc:  # the SDK raises its own kinds (address in use, bad host)
            raise ConfigurationError(f"cannot serve on {p['host']}:{p['port']}: {exc}") from None
        # The readers' node: in this process and context, on no executor (the pump takes from it).
        self._readers = Node(
            "live_view_readers", context=self.context, start_parameter_services=False, enable_rosout=False
        )
        sources = []
        for topic, msg_class in served:
            qos = self._qos(topic.name, p["reader_depth"])
            sub = self._readers.create_subscription(msg_class, topic.name, lambda _: None, qos, raw=True)
            sources.append((topic.name, taker(sub)))
        feed = ViewFeed(self.server)
        feed.warm_up({name: serialize_message(BY_NAME[name].msg_class()()) for name in feed.decode})
        self.pump = LivePump(feed, sources, p["view_rate_hz"])
        self.console = self._console_site() if pilot is not None else None
        self.pump.start()
        wall_timer(self, REPORT_PERIOD_S, self._report)
        self.get_logger().info(
            f"Foxglove live view on ws://{p['host']}:{self.server.port} ({len(topics)} topics); "
            "open it in Foxglove: Open connection, Foxglove WebSocket"
        )

    def _pilot_gate(self) -> PilotGate:
        """The pilot path: a Twist publisher on /pilot/command and a client of the mode service."""
        if not self.params["pilot_token"]:
            raise ConfigurationError("pilot: a pilot_token is needed")
        twist_pub = self.create_publisher(Twist, PILOT_COMMAND.name, PILOT_COMMAND.qos())
        client = self.create_client(SetMode, SET_MODE)

        def publish(values: tuple[float, ...]) -> None:
            msg = Twist()
            (msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z) = values
            twist_pub.publish(msg)

        def set_mode(mode: str, station: str) -> dict[str, Any]:
            try:
                r = call_service(client, SetMode.Request(mode=mode, station=station))
            except RuntimeError as exc:
                return {"accepted": False, "reason": str(exc), "mode": ""}
            return {"accepted": r.accepted, "reason": r.reason, "mode": r.mode}

        gate = PilotGate(self.params["pilot_token"], publish, set_mode, self._node_parameters())
        gate.log = self.get_logger().info
        return gate

    def _console_site(self) -> ConsoleSite:
        """The console page, served beside the pilot path (loopback only, as the view)."""
        from ament_index_python.packages import get_package_share_directory

        root = Path(get_package_share_directory("marine_operator")) / "console"
        p, log = self.params, self.get_logger()
        try:
            site = ConsoleSite(
                root,
                p["host"],
                p["console_port"],
                self.server.port,
                lambda text: log.warning(text, throttle_duration_sec=1.0),
            )
        except OSError as exc:
            raise ConfigurationError(f"console: cannot serve on {p['host']}:{p['console_port']}: {exc}") from None
        log.info(f"console page on http://{url_host(p['host'])}:{site.port}/ (the token goes in the URL's #token=)")
        return site

    def _node_parameters(self) -> NodeParameters:
        """The loop nodes' parameter services, called from the SDK's threads (this node spins them)."""
        clients = {
            node: (
                self.create_client(ListParameters, f"/{node}/list_parameters"),
                self.create_client(GetParameters, f"/{node}/get_parameters"),
                self.create_client(SetParameters, f"/{node}/set_parameters"),
            )
            for node in LOOP_NODES
        }

        def names(node: str) -> list[str]:
            return list(call_service(clients[node][0], ListParameters.Request()).result.names)

        def get(node: str, wanted: list[str]) -> list[Any]:
            return list(call_service(clients[node][1], GetParameters.Request(names=wanted)).values)

        def set_(node: str, values: list[tuple[str, Any]]) -> list[tuple[bool, str]]:
            request = SetParameters.Request(parameters=[RosParameter(name=n, value=v) for n, v in values])
            return [(r.successful, r.reason) for r in call_service(clients[node][2], request).results]

        return NodeParameters(LOOP_NODES, names, get, set_)

    @staticmethod
    def _qos(topic: str, depth: int) -> QoSProfile:
        known = BY_NAME.get(topic, CLOCK)
        if known.latched or not known.per_step:
            return known.qos()
        qos = known.qos()
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
        qos.depth = depth
        return qos

    def _report(self) -> None:
        pump = self.pump
        pilot = f"; pilot: {dict(self.pilot.relay.counts)}" if self.pilot is not None else ""
        self.get_logger().info(
            f"sent {pump.sent} messages in {pump.ticks} ticks, {pump.feed.undecodable} undecodable{pilot}"
        )

    def on_shutdown(self) -> None:
        self.pump.stop()
        if self.console is not None:
            self.console.stop()
        self.server.stop()
        self._readers.destroy_node()
        self._report()


def call_service(client: Any, request: Any) -> Any:
    """A ROS service's reply, from a thread that is not the executor's (the SDK's): RuntimeError when
    the service is not on the graph or does not answer within ``SERVICE_WAIT_S``."""
    if not client.service_is_ready():
        raise RuntimeError(f"{client.srv_name} is not on the graph")
    done = threading.Event()
    future = client.call_async(request)
    future.add_done_callback(lambda _: done.set())
    if not done.wait(SERVICE_WAIT_S) or future.result() is None:
        raise RuntimeError(f"{client.srv_name}: no reply in {SERVICE_WAIT_S} s")
    return future.result()


def taker(sub) -> Callable[[], bytes | None]:
    """The next message's bytes of a raw subscription, or None when its reader is empty."""

    def take() -> bytes | None:
        with sub.handle:
            taken = sub.handle.take_message(sub.msg_type, True)
        return None if taken is None else taken[0]

    return take


def main() -> None:
    main_exit(LiveViewNode, "live_view")


if __name__ == "__main__":
    sys.exit(main())
