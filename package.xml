<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>srs_sim</name>
  <version>0.1.0</version>
  <description>A virtual sucker-rod pumping well: lumped-mass rod string, downhole pump and surface unit (Xing &amp; Dong 2014), stepped in real time with ROS 2 topics, services, dynamometer cards and rosbag2 MCAP recording.</description>
  <maintainer email="dev@srs-sim.invalid">srs_sim developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every import of the running code (srs_sim/), by its rosdep key: ROS packages by name,
       Python packages by their key in ros/rosdistro rosdep/python.yaml. tests/test_packaging.py
       checks that each module the package imports is declared here or named in a comment. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pyarrow</exec_depend>
  <!-- mcap (PyPI "mcap", imported as mcap): the bag writer and readers. rosdep has no key for it
       (rosdistro rosdep/python.yaml has no python3-mcap); install it with pip install mcap. -->
  <!-- zstandard (PyPI "zstandard", imported as zstandard): zstd chunk compression of the bags.
       rosdep has no key for it (no python3-zstandard); install it with pip install zstandard. -->
  <!-- The launch files (launch/*.launch.py) -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ros2launch</exec_depend>

  <!-- mcap_ros2 (the bag reader's decode="mcap_ros2", no ROS needed): its rosdep key installs it with pip. -->
  <exec_depend>mcap-ros2-support</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- rosbags (PyPI "rosbags", the tests' independent bag reader): no rosdep key; pip install rosbags. -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
