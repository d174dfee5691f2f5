"""A run.mcap as a ROS 2 bag (`testbench export`, `--record-format ros2`).

Modules: message_types (a rosbags type store per distro, a builder with ROS defaults), convert
(one pure function per message: Foxglove or testbench JSON to ROS 2), export (`export_ros2`:
the bag directory).
"""
