<?xml version="1.0"?>
<robot name="r">
<link name="base"><inertial><origin xyz="0 0 0.1" rpy="0 0 0.1"/><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial><collision><geometry><box size="0.5 0.3 0.2"/></geometry></collision></link>
<link name="oops"></robot>
