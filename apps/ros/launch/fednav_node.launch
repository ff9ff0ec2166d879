<!-- fednav_node on a robot (16-line LiDAR, IMU, camera) or on a replayed bag (docs/ros.md, README).
     With ROS_PACKAGE_PATH including build/ros (the build writes the package there):
       roslaunch fednav fednav_node.launch sensors:=/path/sensors.yaml [config:=fednav.yaml]
     Replay: sim_time:=true, and rosbag play with its clock option beside it; a bag written by
     fednav simulate has its rig in X.sensors.yaml, and start_topic:=/ground_truth/odom starts the
     node at the recorded pose. -->
<launch>
  <arg name="sensors" doc="fednav sensors.yaml: extrinsics, intrinsics, IMU noise figures" />
  <arg name="config" default="" doc="fednav YAML settings (fednav config prints them); empty: the defaults" />
  <arg name="method" default="federated" />
  <arg name="sim_time" default="false" doc="true when replaying a bag (rosbag play with its clock)" />
  <arg name="imu_topic" default="/imu/data" />
  <arg name="lidar_topic" default="/velodyne_points" />
  <arg name="camera_topic" default="/camera/image_raw" />
  <arg name="camera_compressed" default="false" doc="true: camera_topic is sensor_msgs/CompressedImage" />
  <arg name="start_topic" default="" doc="nav_msgs/Odometry giving the start pose (else start_x, ...)" />

  <param name="/use_sim_time" value="$(arg sim_time)" />
  <node name="fednav_node" pkg="fednav" type="fednav_node" output="screen" required="true">
    <param name="sensors" value="$(arg sensors)" />
    <param name="config" value="$(arg config)" />
    <param name="method" value="$(arg method)" />
    <param name="imu_topic" value="$(arg imu_topic)" />
    <param name="lidar_topic" value="$(arg lidar_topic)" />
    <param name="camera_topic" value="$(arg camera_topic)" />
    <param name="camera_compressed" value="$(arg camera_compressed)" />
    <param name="start_topic" value="$(arg start_topic)" />
    <!-- The start when no start_topic: the robot's pose in the odom frame, yaw from East. -->
    <param name="start_x" value="0.0" />
    <param name="start_y" value="0.0" />
    <param name="start_z" value="0.0" />
    <param name="start_yaw_deg" value="0.0" />
    <!-- Expected frame ids (empty: any); a message of another frame is dropped. -->
    <param name="imu_frame" value="" />
    <param name="lidar_frame" value="" />
    <param name="camera_frame" value="" />
    <param name="odom_frame" value="odom" />
    <param name="base_frame" value="base_link" />
    <param name="max_latency" value="0.06" />
    <param name="tie_window" value="0.005" />
  </node>
</launch>
