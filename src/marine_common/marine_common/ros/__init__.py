"""Node-side helpers shared by the project's nodes (these import rclpy)."""
