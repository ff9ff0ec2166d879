"""Publishes one bad message of each kind fednav_node must drop, then a valid IMU sample that is too
late for the navigator. Usage: publish_bad_messages.py CLOCK_S (the replay's last clock, s)."""
import math
import sys
import time

import genpy
import rospy
from sensor_msgs.msg import Image, Imu, PointCloud2, PointField

now = float(sys.argv[1])
rospy.init_node("fednav_bad_input", anonymous=True)
imu = rospy.Publisher("/imu/data", Imu, queue_size=10)
cloud = rospy.Publisher("/velodyne_points", PointCloud2, queue_size=10)
image = rospy.Publisher("/camera/image_raw", Image, queue_size=10)
deadline = time.time() + 10.0
while time.time() < deadline and min(p.get_num_connections() for p in (imu, cloud, image)) == 0:
    time.sleep(0.1)


def imu_msg(stamp, frame="imu_link", gx=0.0):
    m = Imu()
    m.header.stamp, m.header.frame_id = genpy.Time.from_sec(stamp), frame
    m.angular_velocity.x, m.linear_acceleration.z = gx, 9.81
    return m


imu.publish(imu_msg(now, gx=math.nan))       # non-finite field
imu.publish(imu_msg(now, frame="base_link"))  # wrong frame
imu.publish(imu_msg(now + 5.0))               # stamp in the future
imu.publish(imu_msg(now - 5.0))               # stamp in the past (the node runs with max_age 3 s)
c = PointCloud2()                             # no z field
c.header.stamp, c.header.frame_id = genpy.Time.from_sec(now), "velodyne"
c.height, c.width, c.point_step, c.row_step = 1, 1, 8, 8
c.fields = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1)]
c.data = bytes(8)
cloud.publish(c)
i = Image()                                   # unsupported encoding
i.header.stamp, i.header.frame_id = genpy.Time.from_sec(now), "camera"
i.width, i.height, i.step, i.encoding, i.data = 2, 2, 4, "yuv422", bytes(8)
image.publish(i)
time.sleep(0.3)
imu.publish(imu_msg(now - 1.0))               # valid, but older than what the navigator processed
time.sleep(0.5)
