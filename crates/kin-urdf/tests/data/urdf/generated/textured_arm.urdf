<?xml version="1.0"?>
<robot name="textured_arm">
  <material name="skin">
    <texture />
    <color rgba="1 1 1 1"/>
  </material>
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/base.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l1.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l2">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l2.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l3">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l3.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l4">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l4.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l5">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l5.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="l6">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/l6.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="tool">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/tool.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="s1">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/s1.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <link name="s2">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/s2.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0.123766 -0.192325 0.136591" rpy="-0.849667 0.779911 0.874549"/><axis xyz="0.449720 -0.363092 -0.816037"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="-0.175524 0.063639 0.346902" rpy="-0.975853 -0.052810 1.199899"/><axis xyz="0.074822 0.406111 0.910756"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.111841 -0.114547 0.010802" rpy="-0.707268 0.677979 0.872408"/><axis xyz="0.863858 -0.316636 0.391779"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="j4" type="prismatic"><parent link="l3"/><child link="l4"/><origin xyz="-0.092325 0.112827 0.120578" rpy="0.356994 -0.521666 0.963000"/><axis xyz="0.140033 -0.986937 -0.079658"/><limit lower="-0.05" upper="0.08" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="-0.063108 -0.185525 0.254714" rpy="0.321723 -0.034411 -0.960598"/><axis xyz="0.740392 0.667897 -0.075712"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="j6" type="continuous"><parent link="l5"/><child link="l6"/><origin xyz="0.185967 -0.110856 0.311281" rpy="-0.475621 0.836311 -0.143314"/><axis xyz="0.436485 -0.619149 0.652790"/></joint>
  <joint name="flange" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.157702 -0.018095 0.127157" rpy="0.522947 -0.885076 0.519333"/></joint>
  <joint name="s1" type="revolute"><parent link="l2"/><child link="s1"/><origin xyz="0.148312 -0.125601 0.325091" rpy="0.522096 -0.726245 -0.229089"/><axis xyz="0.382855 0.420442 0.822588"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="s2" type="revolute"><parent link="s1"/><child link="s2"/><origin xyz="0.059938 -0.115106 0.290480" rpy="0.544018 0.895273 0.580789"/><axis xyz="-0.002610 0.138413 -0.990371"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
</robot>
