"""Wire formats without ROS: stamps (the one nanosecond conversion), strict JSON, message contents,
CDR, the run's topics, TFMessage, a Foxglove-protocol client.
"""
