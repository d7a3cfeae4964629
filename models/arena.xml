<mujoco model="arena">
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
  </worldbody>
</mujoco>
