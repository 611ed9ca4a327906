"""ROS-free comparison core: pair measured and predicted streams, compute residuals and metrics,
log them to Rerun, record them into a comparison bag and summarise the run."""
