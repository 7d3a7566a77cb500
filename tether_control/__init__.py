"""Control side of the testbed: pure laws (``tether_control.laws``) and their rclpy nodes."""
