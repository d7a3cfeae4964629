<mujoco model="leader">
  <!-- A Khepera-like robot: a 55 mm cylinder on two driven wheels 53 mm apart and two
       frictionless casters. Frame: x forward (heading), y left, z up; origin at the
       centre of the chassis cylinder. -->
  <compiler autolimits="true" angle="radian"/>
  <default>
    <default class="leader">
      <geom group="1" contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="leader" pos="0 0 0.018" childclass="leader">
      <freejoint name="leader_root"/>
      <geom name="leader_chassis" type="cylinder" size="0.0275 0.015" mass="0.07"
            rgba="0.85 0.85 0.8 1"/>
      <!-- the extension turret on top: it shades rim sensors at grazing light -->
      <geom name="leader_turret" type="cylinder" pos="0 0 0.02" size="0.02 0.005" mass="0.01"
            rgba="0.2 0.5 0.2 1"/>
      <geom name="leader_caster_front" type="sphere" pos="0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <geom name="leader_caster_back" type="sphere" pos="-0.02 0 -0.015" size="0.003" mass="0.001"
            condim="1" priority="1" friction="0 0 0"/>
      <!-- a mast so that the leader casts a shadow the follower can see -->
      <geom name="leader_mast" type="box" pos="0 0 0.09" size="0.006 0.006 0.075" mass="0.005" rgba="0.3 0.3 0.8 1"/>
      <geom name="leader_flag" type="box" pos="0 0 0.15" size="0.004 0.03 0.015" mass="0.002" rgba="0.3 0.3 0.8 1"/>

      <site name="leader_centre" pos="0 0 0" size="0.001"/>
      <body name="leader_wheel_left" pos="0 0.0265 -0.0105">
        <joint name="leader_wheel_left" type="hinge" axis="0 1 0" damping="0.0001"/>
        <geom type="cylinder" size="0.0075 0.002" zaxis="0 1 0" mass="0.004" friction="1 0.0001 0.0001" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="leader_wheel_right" pos="0 -0.0265 -0.0105">
        <joint name="leader_wheel_right" type="hinge" axis="0 1 0" damping="0.0001"/>
        <geom type="cylinder" size="0.0075 0.002" zaxis="0 1 0" mass="0.004" friction="1 0.0001 0.0001" rgba="0.1 0.1 0.1 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- wheel angular velocity, rad/s; force bounded so the robot does not tip -->
    <velocity name="leader_wheel_left" joint="leader_wheel_left" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
    <velocity name="leader_wheel_right" joint="leader_wheel_right" kv="0.004" forcerange="-0.002 0.002" ctrlrange="-40 40"/>
  </actuator>
</mujoco>
