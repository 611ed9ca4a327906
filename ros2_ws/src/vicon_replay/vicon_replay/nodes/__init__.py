"""Thin rclpy nodes around the ROS-free cores."""
