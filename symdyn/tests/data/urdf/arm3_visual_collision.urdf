<?xml version="1.0"?>
<!-- arm3 with the visual and collision geometry of a vendor package (see arm3.urdf for the dynamics). -->
<robot name="arm3">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://arm3_description/meshes/visual/base_link.dae"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.08" length="0.1"/>
      </geometry>
    </collision>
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
    <limit lower="-2.9" upper="2.9" effort="150" velocity="2.1"/>
    <dynamics damping="0.8" friction="1.5"/>
  </joint>
  <link name="shoulder">
    <visual name="shoulder_shell">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://arm3_description/meshes/visual/shoulder.stl" scale="0.001 0.001 0.001"/>
      </geometry>
    </visual>
    <visual>
      <geometry>
        <mesh filename="package://arm3_description/meshes/visual/shoulder_cap.stl" scale="0.001"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://arm3_description/meshes/collision/shoulder.stl" scale="1 1"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.08"/>
      <geometry>
        <sphere radius="0.06"/>
      </geometry>
    </collision>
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
    <limit lower="-1.9" upper="1.9" effort="150" velocity="2.1"/>
    <dynamics damping="0.6" friction="1.1"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0.0 0.01" rpy="0 1.5707963267948966 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.032" ixy="0" ixz="0" iyy="0.031" iyz="0" izz="0.0035"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="file:///opt/arm3/meshes/upper_arm.obj" scale=""/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <capsule radius="0.04" length="0.4"/>
      </geometry>
    </collision>
  </link>
  <joint name="forearm_slide" type="prismatic">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 -0.2"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" effort="300" velocity="0.4"/>
    <dynamics damping="20" friction="4"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.12 0 0" rpy="0 0 0"/>
      <mass value="1.4"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0071" iyz="0" izz="0.0071"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.25 0.05 0.05"/>
      </geometry>
    </visual>
    <!-- The simplified hull is not published: an empty geometry, as the exporter writes it. -->
    <collision>
      <geometry/>
    </collision>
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
    <visual>
      <geometry>
        <mesh filename="package://arm3_gripper/meshes/hand.DAE" scale="1.0 1.0 1.0 1.0"/>
      </geometry>
    </visual>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="flange"/>
    <child link="finger_left"/>
    <origin xyz="0 0.01 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://arm3_gripper/meshes/finger.stl"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://arm3_gripper/meshes/finger.stl"/>
      </geometry>
    </collision>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="flange"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.01 0.06" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://arm3_gripper/meshes/finger.stl"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://arm3_gripper/meshes/finger.stl"/>
      </geometry>
    </collision>
  </link>
</robot>
