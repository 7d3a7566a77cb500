"""Wire contract of the testbed: topic names, QoS, and message <-> core conversions.

Standard ROS 2 interfaces only (no custom .msg), documented in docs/interfaces.md. Everything
here except ``qos`` is importable and usable without ``rclpy.init`` (messages are plain
Python objects), so the contract is tested without a ROS graph.
"""
