<?xml version="1.0"?>
<!-- The ROS package roslaunch finds fednav_node in; the build copies it to build/ros/fednav/. -->
<package format="2">
  <name>fednav</name>
  <version>0.1.0</version>
  <description>Indoor positioning by a federated Kalman filter over IMU, 16-line LiDAR and camera.</description>
  <maintainer email="fednav@localhost">fednav</maintainer>
  <license>as the fednav repository</license>
</package>
