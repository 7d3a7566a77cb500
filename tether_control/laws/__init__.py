"""Pure control laws: an object with ``command(snapshot) -> Command``; no rclpy."""
