<?xml version="1.0" encoding="utf-8"?>
<!--
  RoboBK arm for Drake.

  Kinematic chain, joint origins and axes, masses, centres of mass and inertia
  tensors are the seed's SolidWorks export (appendix of the thesis) unchanged.
  Changed from the seed, and why:
  * the STL meshes are not available: visual and collision geometry are boxes
    and cylinders of the real links' size;
  * joint limits are the DH table's (mapped to URDF angles, see models/arm.yaml:
    q_urdf = sign * q_dh + offset), not the placeholder +-3.14;
  * velocity limits come from the steppers (max steps/s / steps per rev * 2 pi):
    J1 800/4800, J2 and J3 800/4000, J4 380/2048 rev/s; effort is the holding
    torque x belt reduction x eta (0.9 on the belts);
  * a spoon bowl (40 x 25 mm) sits at Link_tool, whose origin is the bowl's centre;
  * the seed's "ground" link (a 10 m plate) is dropped: the scene's table replaces it;
  * ROS transmissions and the Gazebo plugin are dropped (not used by Drake).
-->
<robot name="robobk">
  <material name="grey"><color rgba="0.75 0.75 0.75 1"/></material>
  <material name="white"><color rgba="0.96 0.96 0.95 1"/></material>
  <material name="dark"><color rgba="0.35 0.35 0.35 1"/></material>
  <material name="steel"><color rgba="0.8 0.8 0.85 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0.0468000592995429 -9.78453298031929E-07 0.0108831624523131" rpy="0 0 0"/>
      <mass value="0.235394988200003"/>
      <inertia ixx="0.00017792297819014" ixy="2.57069719971704E-10" ixz="-4.4831076156236E-06"
               iyy="0.000574466470315655" iyz="8.05097386419217E-10" izz="0.000740732568412719"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 0.0185" rpy="0 0 0"/>
      <geometry><box size="0.16 0.14 0.037"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="base_collision">
      <origin xyz="0.03 0 0.0185" rpy="0 0 0"/>
      <geometry><box size="0.16 0.14 0.037"/></geometry>
    </collision>
  </link>

  <link name="Link_1">
    <inertial>
      <origin xyz="-0.00448652892293219 6.12942803739949E-06 0.0437134740389649" rpy="0 0 0"/>
      <mass value="0.680889778304849"/>
      <inertia ixx="0.000694993880297736" ixy="1.93545050745036E-07" ixz="3.12516172213851E-05"
               iyy="0.000591458301361505" iyz="9.43125126491587E-08" izz="0.000859356675763497"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0475" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="column_collision">
      <origin xyz="0 0 0.0475" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
    </collision>
  </link>
  <joint name="Joint_1" type="revolute">
    <origin xyz="0 0 0.037" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="Link_1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="2.16" velocity="1.04719755"/>
  </joint>

  <link name="Link_2">
    <inertial>
      <origin xyz="-0.0302698200579945 3.10319955295635E-06 0.0486298800043187" rpy="0 0 0"/>
      <mass value="0.340007908318219"/>
      <inertia ixx="0.000811506769730464" ixy="-1.32608457566965E-09" ixz="9.69085594591264E-06"
               iyy="0.000671912472769019" iyz="-2.18735494241919E-08" izz="0.000158789300088672"/>
    </inertial>
    <visual>
      <origin xyz="-0.015 0 0.072" rpy="0 0 0"/>
      <geometry><box size="0.025 0.04 0.184"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="upper_arm_collision">
      <origin xyz="-0.015 0 0.072" rpy="0 0 0"/>
      <geometry><box size="0.025 0.04 0.184"/></geometry>
    </collision>
  </link>
  <joint name="Joint_2" type="revolute">
    <origin xyz="-0.034 0 0.1185" rpy="0 0 0"/>
    <parent link="Link_1"/>
    <child link="Link_2"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-4.08407045" upper="0.94247780" effort="1.26" velocity="1.25663706"/>
  </joint>

  <link name="Link_3">
    <inertial>
      <origin xyz="0.0381719053763429 -3.19914930681121E-06 0.0381144655868358" rpy="0 0 0"/>
      <mass value="0.394126112012252"/>
      <inertia ixx="0.000638101627459446" ixy="7.71890824312977E-10" ixz="-9.99944821613126E-06"
               iyy="0.000589789219214866" iyz="-1.19382836891704E-08" izz="0.000111974819748886"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.14"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="forearm_collision">
      <origin xyz="0.05 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.14"/></geometry>
    </collision>
  </link>
  <joint name="Joint_3" type="revolute">
    <origin xyz="-0.04 0 0.144" rpy="0 0 0"/>
    <parent link="Link_2"/>
    <child link="Link_3"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.70526034" upper="2.70526034" effort="2.475" velocity="1.25663706"/>
  </joint>

  <link name="Link_4">
    <inertial>
      <origin xyz="0.00599999871668854 -0.000224549997759475 0.0273469778514014" rpy="0 0 0"/>
      <mass value="0.00118182281041904"/>
      <inertia ixx="2.75102561623165E-07" ixy="1.44823186496416E-14" ixz="-2.96008751252037E-14"
               iyy="2.8742558912867E-07" iyz="4.10830209999222E-09" izz="1.69404305672287E-08"/>
    </inertial>
    <visual>
      <origin xyz="0.006 0 0.024" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.048"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="spoon_handle_collision">
      <origin xyz="0.006 0 0.024" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.048"/></geometry>
    </collision>
  </link>
  <joint name="Joint_4" type="revolute">
    <origin xyz="0.0677 0 0.12" rpy="0 0 0"/>
    <parent link="Link_3"/>
    <child link="Link_4"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="0.04" velocity="1.16582540"/>
  </joint>

  <link name="Link_tool">
    <inertial>
      <origin xyz="3.636E-05 0.00011904 -1.149E-05" rpy="0 0 0"/>
      <mass value="8.1812E-09"/>
      <inertia ixx="5.1133E-17" ixy="1.1693E-48" ixz="-7.4184E-65" iyy="5.1133E-17"
               iyz="2.059E-80" izz="5.1133E-17"/>
    </inertial>
    <!-- spoon bowl: 40 mm along the handle (z), 25 mm across (x), 6 mm deep (y) -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.006 0.040"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="spoon_bowl_collision">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.006 0.040"/></geometry>
    </collision>
  </link>
  <joint name="Joint_tool" type="fixed">
    <origin xyz="0.006 -0.0016819 0.06302" rpy="0 0 0"/>
    <parent link="Link_4"/>
    <child link="Link_tool"/>
  </joint>

  <link name="Camera_Link">
    <inertial>
      <origin xyz="-1.5613E-16 -0.0052449 -0.015438" rpy="0 0 0"/>
      <mass value="0.0026998"/>
      <inertia ixx="2.1472E-07" ixy="1.8526E-21" ixz="-1.2499E-21" iyy="2.7594E-07"
               iyz="-3.9771E-08" izz="1.5735E-07"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 -0.012" rpy="0 0 0"/>
      <geometry><box size="0.022 0.032 0.024"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="camera_collision">
      <origin xyz="0 -0.005 -0.012" rpy="0 0 0"/>
      <geometry><box size="0.022 0.032 0.024"/></geometry>
    </collision>
  </link>
  <joint name="Joint_camera" type="fixed">
    <origin xyz="0.0555 -0.044098 0.11559" rpy="1.5498 0 0"/>
    <parent link="Link_3"/>
    <child link="Camera_Link"/>
  </joint>
</robot>
