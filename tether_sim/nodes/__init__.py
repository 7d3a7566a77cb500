"""rclpy adapters: runtime plumbing shared by every node, and the lockstep loops.

Nodes only convert messages (``tether_msgs_py``) and call the core; nothing here integrates.
"""
