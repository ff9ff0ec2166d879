<!-- The federated filter over three nodes (docs/ros.md, "The federation over three nodes"): the
     main filter, the INS/LiDAR sub-filter with the LiDAR odometry, the INS/VO sub-filter with the
     VO, exchanging fednav/LocalSolution and fednav/FusionReset messages. Each node can run on its
     own machine (ROS_MASTER_URI). With ROS_PACKAGE_PATH including build/ros:
       roslaunch fednav fednav_federation.launch sensors:=/path/sensors.yaml [config:=fednav.yaml]
     Replay: sim_time:=true, and rosbag play with its clock option beside it; start_topic as for
     fednav_node.launch. The robot's pose is the main filter's: /fednav_main/odom and the tf. -->
<launch>
  <arg name="sensors" doc="fednav sensors.yaml: extrinsics, intrinsics, IMU noise figures" />
  <arg name="config" default="" doc="fednav YAML settings (fednav config prints them); empty: the defaults" />
  <arg name="method" default="federated" doc="federated, federated-classic or federated-adaptive" />
  <arg name="sim_time" default="false" doc="true when replaying a bag (rosbag play with its clock)" />
  <arg name="imu_topic" default="/imu/data" />
  <arg name="lidar_topic" default="/velodyne_points" />
  <arg name="camera_topic" default="/camera/image_raw" />
  <arg name="camera_compressed" default="false" doc="true: camera_topic is sensor_msgs/CompressedImage" />
  <arg name="start_topic" default="" doc="nav_msgs/Odometry giving the start pose (else start_x, ...)" />
  <arg name="max_latency" default="0.06" />

  <param name="/use_sim_time" value="$(arg sim_time)" />
  <!-- The main filter: the IMU, the static alignment and the start, the non-holonomic constraint,
       the fusion of the sub-filters' solutions; publishes the fused pose and the resets. -->
  <node name="fednav_main" pkg="fednav" type="fednav_node" output="screen" required="true">
    <param name="role" value="main" />
    <param name="sensors" value="$(arg sensors)" />
    <param name="config" value="$(arg config)" />
    <param name="method" value="$(arg method)" />
    <param name="imu_topic" value="$(arg imu_topic)" />
    <param name="start_topic" value="$(arg start_topic)" />
    <param name="start_x" value="0.0" />
    <param name="start_y" value="0.0" />
    <param name="start_z" value="0.0" />
    <param name="start_yaw_deg" value="0.0" />
    <param name="max_latency" value="$(arg max_latency)" />
  </node>
  <!-- The sub-filters start from the main filter's first reset; one that is restarted starts from
       its latest and takes part again. -->
  <node name="fednav_lidar" pkg="fednav" type="fednav_node" output="screen" respawn="true">
    <param name="role" value="lidar" />
    <param name="sensors" value="$(arg sensors)" />
    <param name="config" value="$(arg config)" />
    <param name="method" value="$(arg method)" />
    <param name="imu_topic" value="$(arg imu_topic)" />
    <param name="lidar_topic" value="$(arg lidar_topic)" />
    <param name="max_latency" value="$(arg max_latency)" />
  </node>
  <node name="fednav_camera" pkg="fednav" type="fednav_node" output="screen" respawn="true">
    <param name="role" value="camera" />
    <param name="sensors" value="$(arg sensors)" />
    <param name="config" value="$(arg config)" />
    <param name="method" value="$(arg method)" />
    <param name="imu_topic" value="$(arg imu_topic)" />
    <param name="camera_topic" value="$(arg camera_topic)" />
    <param name="camera_compressed" value="$(arg camera_compressed)" />
    <param name="max_latency" value="$(arg max_latency)" />
  </node>
</launch>
