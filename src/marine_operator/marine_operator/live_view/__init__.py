"""The live view: a Foxglove WebSocket server for a running graph or a recorded bag (no rclpy here)."""
