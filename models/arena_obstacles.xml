<mujoco model="arena_obstacles">
  <!-- The 1 m square arena of experiment I-a: a floor and 5 cm walls. The light is
       the scenario's (0.5 m above the centre). -->
  <compiler autolimits="true" angle="radian"/>
  <option integrator="implicit"/>
  <worldbody>
    <geom name="floor" type="plane" size="0.6 0.6 0.05" rgba="0.9 0.9 0.9 1" condim="3"/>
    <geom name="wall_east" type="box" pos="0.505 0 0.025" size="0.005 0.51 0.025" rgba="0.5 0.5 0.5 1"/>
    <geom name="wall_west" type="box" pos="-0.505 0 0.025" size="0.005 0.51 0.025" rgba="0.5 0.5 0.5 1"/>
    <geom name="wall_north" type="box" pos="0 0.505 0.025" size="0.51 0.005 0.025" rgba="0.5 0.5 0.5 1"/>
    <geom name="wall_south" type="box" pos="0 -0.505 0.025" size="0.51 0.005 0.025" rgba="0.5 0.5 0.5 1"/>
    <!-- obstacles for obstacle avoidance (condition c) -->
    <geom name="obstacle0" type="box" pos="0.22 0.2 0.04" size="0.05 0.08 0.04" euler="0 0 0.3" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle1" type="box" pos="-0.25 0.22 0.04" size="0.1 0.03 0.04" euler="0 0 0" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle2" type="box" pos="-0.2 -0.24 0.04" size="0.04 0.1 0.04" euler="0 0 0.5" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle3" type="box" pos="0.25 -0.22 0.04" size="0.08 0.04 0.04" euler="0 0 -0.4" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle4" type="cylinder" pos="0.0 0.0 0.04" size="0.05 0.04" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle5" type="cylinder" pos="0.0 0.33 0.04" size="0.03 0.04" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle6" type="cylinder" pos="0.35 0.02 0.04" size="0.03 0.04" rgba="0.7 0.4 0.3 1"/>
    <geom name="obstacle7" type="cylinder" pos="-0.36 -0.02 0.04" size="0.03 0.04" rgba="0.7 0.4 0.3 1"/>
  </worldbody>
</mujoco>
