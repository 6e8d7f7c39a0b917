<mujoco model="forcesled_rig">
  <!-- A lab's own force-controlled rig (not a copy of a shipped one): a 20 kg sled on a 1 m
       rail, ONE linear forcer in torque mode on the -x side joined to the sled by a stiff load
       link with a load cell, no spring, no wave maker. x along the rail, positive away from
       the forcer. The link's stiffness and damping are the scenario's actuation.link_* keys
       (the twin sets them on the tendon; the values here are placeholders). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <default class="rail">
      <joint type="slide" axis="1 0 0" limited="true" damping="0" armature="0"
             solreflimit="0.03 1.0" solimplimit="0.95 0.99 0.001"/>
      <geom type="box" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <geom name="rail" type="box" size="0.5 0.03 0.02" pos="0 0 -0.05" contype="0" conaffinity="0"/>
    <body name="sled" pos="0 0 0">
      <inertial pos="0 0 0" mass="20.0" diaginertia="0.1 0.2 0.2"/>
      <joint name="sled_x" class="rail" range="-0.3 0.3" margin="0.02" frictionloss="1.0"/>
      <geom name="sled_body" class="rail" size="0.1 0.1 0.05"/>
      <site name="sled_eye" pos="-0.1 0 0.05" size="0.01"/>
    </body>
    <body name="forcer" pos="-0.25 0 0">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.004 0.008 0.008"/>
      <joint name="forcer_x" class="rail" range="-0.2 0.2" margin="0.02" frictionloss="0.5"/>
      <geom name="forcer_carriage" class="rail" size="0.06 0.06 0.03"/>
      <site name="forcer_eye" pos="0.06 0 0.05" size="0.01"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="link" stiffness="250000" springlength="0.09" damping="35" width="0.004">
      <site site="sled_eye"/>
      <site site="forcer_eye"/>
    </spatial>
  </tendon>
  <actuator>
    <general name="forcer_force" joint="forcer_x" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="sled_stick" joint="sled_x" gaintype="fixed" gainprm="0" biastype="affine"
             biasprm="0 0 0"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0"/>
  </keyframe>
</mujoco>
