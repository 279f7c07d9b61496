<?xml version="1.0"?>
<!-- Written by kin-urdf from a modified-DH chain of 6 joints: link_i is DH frame {i}. -->
<robot name="kin_chain" version="1.0">
  <link name="base_link"/>
  <link name="link_0"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool"/>
  <joint name="base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="link_0"/>
    <origin xyz="0.0 0.0 0.0" rpy="-0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint_1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0.0 0.0 0.089159" rpy="-0.0 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="-0.425 0.0 0.0" rpy="-0.0 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="-0.39225 0.0 0.10915" rpy="-0.0 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.0 -0.09464999999999998 2.7755575615628914e-17" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.0 0.0823 1.3877787807814457e-17" rpy="-1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="0"/>
  </joint>
  <joint name="tool_fixed_joint" type="fixed">
    <parent link="link_6"/>
    <child link="tool"/>
    <origin xyz="0.0 0.0 0.0" rpy="-0.0 -0.0 0.0"/>
  </joint>
</robot>
