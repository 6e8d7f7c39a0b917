<mujoco>
  <!-- Default classes by role for the RTHMT dry rig. Numbers cite
       the thesis (Moen, NTNU 2014; docs/rig-facts.md), section in brackets. -->
  <default>
    <default class="wagon">
      <!-- All wagons run on the same linear rail [5, fig 5.8]; armature 0 because the ironless
           AL3806 forcer has no rotating parts [5]. -->
      <joint type="slide" axis="1 0 0" limited="true" damping="0" armature="0"
             solreflimit="0.03 1.0" solimplimit="0.95 0.99 0.001"/>
      <geom type="box" contype="0" conaffinity="0" group="1"/>
    </default>
    <default class="spring">
      <!-- 60.9 N/m measured, linear between 0.17 and 0.70 m [6]; the tendon is a straight line
           between its two hook sites. -->
      <tendon limited="false" stiffness="60.9" damping="0" width="0.004" rgba="0.8 0.6 0.1 1"/>
    </default>
    <default class="hook">
      <site type="sphere" size="0.008" rgba="0.2 0.2 0.2 1" group="2"/>
    </default>
  </default>
</mujoco>
