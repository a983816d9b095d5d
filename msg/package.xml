<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>dragline_msgs</name>
  <version>0.1.0</version>
  <description>
    Interfaces of the dragline_equilibrium node (dragline-equilibrium): length commands, the
    rigging equilibrium it computes (bucket pose, carry angle, body poses, rope tensions, settle
    report, loads against the rated loads and the tight line, payload estimates) and the Settle
    service. SI units throughout (REP 103).
  </description>
  <maintainer email="dragline-equilibrium@users.noreply.github.com">dragline-equilibrium maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
