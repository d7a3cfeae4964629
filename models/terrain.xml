<mujoco model="terrain">
  <!-- The 2 m square uneven terrain of experiment I-b: a height field whose heights the
       simulator draws from the scenario's seed (smooth bumps up to 2 cm). The light is
       the scenario's (2 m above the centre). -->
  <compiler autolimits="true" angle="radian"/>
  <option integrator="implicit"/>
  <asset>
    <hfield name="terrain" nrow="41" ncol="41" size="1 1 0.02 0.05"/>
  </asset>
  <worldbody>
    <geom name="terrain" type="hfield" hfield="terrain" condim="3" rgba="0.6 0.7 0.5 1"/>
  </worldbody>
</mujoco>
