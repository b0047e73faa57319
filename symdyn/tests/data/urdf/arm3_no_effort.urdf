<?xml version="1.0"?>
<!-- arm3 with <limit> elements that give no effort (see arm3.urdf). -->
<robot name="arm3">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.1"/>
    <dynamics damping="0.8" friction="1.5"/>
  </joint>
  <link name="shoulder">
    <inertial>
      <origin xyz="0.01 -0.02 0.08" rpy="0 0 0.3"/>
      <mass value="3.2"/>
      <inertia ixx="0.011" ixy="0.0004" ixz="-0.0002" iyy="0.013" iyz="0.0001" izz="0.007"/>
    </inertial>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0.05 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9" upper="1.9" velocity="2.1"/>
    <dynamics damping="0.6" friction="1.1"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0.0 0.01" rpy="0 1.5707963267948966 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.032" ixy="0" ixz="0" iyy="0.031" iyz="0" izz="0.0035"/>
    </inertial>
  </link>
  <joint name="forearm_slide" type="prismatic">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 -0.2"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" velocity="0.4"/>
    <dynamics damping="20" friction="4"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.12 0 0" rpy="0 0 0"/>
      <mass value="1.4"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0071" iyz="0" izz="0.0071"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="forearm"/>
    <child link="flange"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="flange"/>
    <child link="finger_left"/>
    <origin xyz="0 0.01 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="flange"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.01 0.06" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
  </link>
</robot>
