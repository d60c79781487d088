"""Robot files and helpers for the robot-description tests (tests/test_robot_description.py)."""
