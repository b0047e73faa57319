<?xml version="1.0"?>
<!-- A 7-DOF arm with general (not right-angle) joint rotations and tilted joint axes. -->
<robot name="arm7_general">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.0096 0.0679 -0.0055" rpy="0.02382 0.25977 0.58595"/><mass value="2.083"/><inertia ixx="0.04833" ixy="-0.00162" ixz="-0.00079" iyy="0.03702" iyz="-0.00164" izz="0.03424"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.0310 -0.0733 0.0772" rpy="-0.68501 -0.97000 0.05676"/><mass value="3.334"/><inertia ixx="0.06665" ixy="-0.00176" ixz="-0.00124" iyy="0.05443" iyz="-0.00103" izz="0.06531"/></inertial></link>
  <link name="l3"><inertial><origin xyz="-0.0058 -0.0095 0.0548" rpy="0.32490 -0.08534 -0.44367"/><mass value="0.605"/><inertia ixx="0.05058" ixy="0.00199" ixz="0.00198" iyy="0.04990" iyz="0.00136" izz="0.04566"/></inertial></link>
  <link name="l4"><inertial><origin xyz="-0.0296 -0.0433 -0.0338" rpy="0.69317 -0.22697 0.91608"/><mass value="2.977"/><inertia ixx="0.03928" ixy="0.00139" ixz="-0.00200" iyy="0.05083" iyz="-0.00116" izz="0.02647"/></inertial></link>
  <link name="l5"><inertial><origin xyz="-0.0048 0.0769 -0.0164" rpy="-0.46045 -0.82571 -0.33483"/><mass value="3.686"/><inertia ixx="0.03459" ixy="0.00186" ixz="0.00103" iyy="0.05928" iyz="-0.00153" izz="0.03980"/></inertial></link>
  <link name="l6"><inertial><origin xyz="-0.0638 -0.0704 0.0475" rpy="-0.61863 0.46379 -0.73807"/><mass value="1.362"/><inertia ixx="0.03579" ixy="0.00057" ixz="-0.00153" iyy="0.04524" iyz="-0.00032" izz="0.03188"/></inertial></link>
  <link name="l7"><inertial><origin xyz="-0.0368 0.0753 0.0485" rpy="-0.21145 0.70875 0.28367"/><mass value="1.245"/><inertia ixx="0.05162" ixy="-0.00160" ixz="0.00196" iyy="0.04835" iyz="-0.00115" izz="0.02802"/></inertial></link>
  <joint name="j1" type="revolute"><origin xyz="-0.0725 0.0818 0.1322" rpy="-0.48882 -1.02384 -0.98372"/><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j2" type="revolute"><origin xyz="0.0248 -0.0771 0.2003" rpy="-0.30791 -0.11230 1.10192"/><parent link="l1"/><child link="l2"/><axis xyz="0 0.6 0.8"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j3" type="revolute"><origin xyz="-0.0049 0.0224 0.2666" rpy="-0.76121 -0.83008 0.98022"/><parent link="l2"/><child link="l3"/><axis xyz="1 0 0"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j4" type="prismatic"><origin xyz="0.0953 -0.0752 0.0975" rpy="0.57462 1.05697 -0.72818"/><parent link="l3"/><child link="l4"/><axis xyz="0.48 0.6 0.64"/><limit lower="-0.2" upper="0.2" velocity="0.5" effort="100"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j5" type="revolute"><origin xyz="0.1350 0.1147 0.2009" rpy="-0.18850 -0.95078 -1.10713"/><parent link="l4"/><child link="l5"/><axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j6" type="revolute"><origin xyz="0.1388 -0.0785 0.2261" rpy="-0.58324 0.77692 0.23152"/><parent link="l5"/><child link="l6"/><axis xyz="0.36 -0.48 0.8"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
  <joint name="j7" type="continuous"><origin xyz="-0.0620 -0.0974 0.2301" rpy="-1.03494 -0.65185 0.14248"/><parent link="l6"/><child link="l7"/><axis xyz="0 0 -1"/><limit lower="-2.6" upper="2.6" velocity="2.0" effort="50"/><dynamics damping="0.05" friction="0.1"/></joint>
</robot>
