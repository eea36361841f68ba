"""The guidance a DP operator reads: thruster loads, the command against capability, deviations
against operational limits, alarms, and an exercise's score sheet. Pure: no rclpy."""
