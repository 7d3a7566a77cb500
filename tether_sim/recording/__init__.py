"""MCAP recording of a run: writer, reader and definitions, with no rclpy (nodes use them)."""
