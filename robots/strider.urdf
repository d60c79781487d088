<?xml version="1.0" encoding="utf-8"?>
<!-- STriDER, the thesis's tripod, written from the numbers of robots/strider.toml (Table 1.2
     with alpha_2 = +90 deg, offsets theta1 + 90 and theta2 - 90 deg, H_B^{0i} = Rz(psi_i) Tx(L0),
     psi = 0, 120, 240 deg). Each joint frame is the DH frame whose z is the joint axis, so the
     joint angles are the thesis angles (theta2i, theta3i, theta4i): rotator, flexure, knee.
     theta2i: origin Rz(psi_i) Tx(L0) Rz(theta1 + 90) Rx(90) with theta1 = 0 (L1 = 0);
     theta3i: Rz(-90) Tz(L2) Rx(90); theta4i: Tx(L3); the foot: Tx(L4). Metres, radians. -->
<robot name="strider">
  <link name="body"/>
  <!-- leg 1: psi = 0 deg -->
  <link name="rotator1"/>
  <link name="thigh1"/>
  <link name="shank1"/>
  <link name="foot1"/>
  <joint name="theta21" type="continuous">
    <parent link="body"/>
    <child link="rotator1"/>
    <origin xyz="0.0935 0.0 0.0" rpy="1.5707963267948966 0.0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta31" type="continuous">
    <parent link="rotator1"/>
    <child link="thigh1"/>
    <origin xyz="0.0 0.0 0.0935" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta41" type="continuous">
    <parent link="thigh1"/>
    <child link="shank1"/>
    <origin xyz="0.5 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="foot1_fixed" type="fixed">
    <parent link="shank1"/>
    <child link="foot1"/>
    <origin xyz="1.3 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <!-- leg 2: psi = 120 deg -->
  <link name="rotator2"/>
  <link name="thigh2"/>
  <link name="shank2"/>
  <link name="foot2"/>
  <joint name="theta22" type="continuous">
    <parent link="body"/>
    <child link="rotator2"/>
    <origin xyz="-0.04674999999999998 0.08097337525384501 0.0" rpy="1.5707963267948966 0.0 -2.6179938779914944"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta32" type="continuous">
    <parent link="rotator2"/>
    <child link="thigh2"/>
    <origin xyz="0.0 0.0 0.0935" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta42" type="continuous">
    <parent link="thigh2"/>
    <child link="shank2"/>
    <origin xyz="0.5 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="foot2_fixed" type="fixed">
    <parent link="shank2"/>
    <child link="foot2"/>
    <origin xyz="1.3 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <!-- leg 3: psi = 240 deg -->
  <link name="rotator3"/>
  <link name="thigh3"/>
  <link name="shank3"/>
  <link name="foot3"/>
  <joint name="theta23" type="continuous">
    <parent link="body"/>
    <child link="rotator3"/>
    <origin xyz="-0.04675000000000004 -0.08097337525384499 0.0" rpy="1.5707963267948966 0.0 -0.5235987755982991"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta33" type="continuous">
    <parent link="rotator3"/>
    <child link="thigh3"/>
    <origin xyz="0.0 0.0 0.0935" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta43" type="continuous">
    <parent link="thigh3"/>
    <child link="shank3"/>
    <origin xyz="0.5 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="foot3_fixed" type="fixed">
    <parent link="shank3"/>
    <child link="foot3"/>
    <origin xyz="1.3 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
