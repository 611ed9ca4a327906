"""Console entry points of origami_twin (thin argparse shells over the ROS-free libraries)."""
