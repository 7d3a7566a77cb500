"""ROS 2 controller nodes: one per control scheme, each a thin wrapper around its pure law."""
