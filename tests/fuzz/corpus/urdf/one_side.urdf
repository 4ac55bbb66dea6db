<?xml version="1.0"?>
<robot name="r">
<link name="base"><inertial><origin xyz="0 0 0.1" rpy="0 0 0.1"/><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial><collision><geometry><box size="0.5 0.3 0.2"/></geometry></collision></link>
<link name="l"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.05"/></geometry></collision><visual><geometry><sphere radius="0.1"/></geometry><material name="m"><color rgba="0.1 0.1 0.1 1"/></material></visual></link><joint name="l_joint" type="continuous"><parent link="base"/><child link="l"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
