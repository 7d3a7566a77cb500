"""Pure control laws: a snapshot in, a Command out; numpy only, no ROS."""
