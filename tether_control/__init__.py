"""Control side of the testbed: pure control laws (``laws``) and their ROS nodes (``nodes``)."""
