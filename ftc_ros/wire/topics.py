"""The run's topics and their types: what the nodes publish and the recorder records."""

#: law signal -> topic under /controller/ (sensor_msgs/JointState: name = joints, position = values)
SIGNAL_TOPICS = {
    "e": "tracking_error",           # e = q_d - q
    "eps": "sync_error",             # epsilon = T e (Eq. 12)
    "S": "sliding_surface",          # S (Eq. 15 / 48 / 50)
    "E": "coupled_error",            # E (Eq. 49)
    "phi_hat": "observer_estimate",  # phi_hat (Eq. 52)
    "d_hat": "disturbance_estimate",  # M(q) phi_hat: the observer's disturbance in torque (fault detection)
    "zeta_hat": "nn_estimate",       # zeta_hat = W^T Psi (Eq. 37)
    "tau2": "robust_term",           # tau2 (Eq. 19)
    "weights": "nn_weights",         # name = <joint>.w<k>, position = W row-major (joint, weight) (Eq. 33)
}

RUN_TOPICS = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/plant/true_joint_states": "sensor_msgs/msg/JointState",   # the truth, when the encoders lie (sensor.*)
    "/joint_commands": "sensor_msgs/msg/JointState",
    "/reference": "trajectory_msgs/msg/JointTrajectory",
    "/fault_status": "diagnostic_msgs/msg/DiagnosticArray",
    "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
    "/robot_description": "std_msgs/msg/String",
    "/controller/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",   # fault detections by the controller
    **{f"/controller/{topic}": "sensor_msgs/msg/JointState" for topic in SIGNAL_TOPICS.values()},
}

#: What a recorder and the live view derive from /joint_states with the URDF of /robot_description
#: when no node publishes it (the tf2_msgs package is not among the wheels): robot_state_publisher's.
DERIVED_TOPICS = {"/tf": "tf2_msgs/msg/TFMessage", "/tf_static": "tf2_msgs/msg/TFMessage"}
#: Transient local topics: a late subscriber gets the last sample.
LATCHED_TOPICS = ("/reference", "/robot_description")

#: The recorder's acknowledgement (std_msgs/Header, stamp = the newest /joint_states it has
#: written): a lockstep plant does not run more than ``recorder_lead`` periods ahead of it.
RECORDER_PROGRESS = "/recorder/progress"
