<?xml version="1.0"?>
<!-- Written by kin-urdf from a modified-DH chain of 7 joints: link_i is DH frame {i}. -->
<robot name="kin_chain" version="1.0">
  <link name="base_link"/>
  <link name="link_0"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="link_7"/>
  <link name="tool"/>
  <joint name="base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="link_0"/>
    <origin xyz="0.0 0.0 0.0" rpy="-0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint_1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0.0 0.0 0.333" rpy="-0.0 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.0 -0.316 5.551115123125783e-17" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.0825 0.0 0.0" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="-0.0825 0.384 5.551115123125783e-17" rpy="-1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="0" velocity="0"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.088 0.0 0.0" rpy="1.5707963267948963 -0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="0"/>
  </joint>
  <joint name="tool_fixed_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="0.0 0.0 0.107" rpy="-0.0 -0.0 0.0"/>
  </joint>
</robot>
