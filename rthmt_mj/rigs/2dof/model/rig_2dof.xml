<mujoco model="rthmt_2dof_rig">
  <!-- Two-degree-of-freedom dry RTHMT rig: the 1-DOF rig (rig.xml) duplicated for sway, as
       the thesis proposes [10]. x surge (towards the right drive), y sway (towards the back
       drive). A cross table keeps each pair of springs on its own axis whatever the other
       axis does: the surge springs pull on a surge yoke that runs on the x rail and carries
       the carriage's y rail; the sway springs pull on a sway yoke that runs on a y rail and
       carries an x rail the carriage rolls along (the equality constraint below). Springs
       tied to the carriage itself would swing off their axis when it moves along the other
       one, and their pretension would add a stiffness across it (2 T / L, about 90 N/m).
       Numbers without a thesis section are assumptions, explained in models/README.md. -->
  <include file="../../common/rig_defaults.xml"/>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>

  <worldbody>
    <light name="key_light" pos="0 -2 3" dir="0 0.5 -1"/>
    <geom name="rail_x" type="box" size="1.5 0.03 0.02" pos="0 0 -0.05" rgba="0.5 0.5 0.55 1"
          contype="0" conaffinity="0"/>
    <geom name="rail_y" type="box" size="0.03 1.5 0.02" pos="0 0 -0.09" rgba="0.5 0.5 0.55 1"
          contype="0" conaffinity="0"/>

    <!-- surge pair, as in rig.xml -->
    <body name="drive_left" pos="-0.635 0 0">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <joint name="drive_left_slide" class="wagon" range="-0.845 0.35" margin="0.03" frictionloss="5.0"/>
      <geom name="drive_left_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.3 0.8 1"/>
      <site name="drive_left_hook" class="hook" pos="0.1 0 0.04"/>
    </body>
    <body name="drive_right" pos="0.635 0 0">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <joint name="drive_right_slide" class="wagon" range="-0.35 0.845" margin="0.03" frictionloss="5.0"/>
      <geom name="drive_right_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.6 0.3 1"/>
      <site name="drive_right_hook" class="hook" pos="-0.1 0 0.04"/>
    </body>

    <!-- sway pair: the same drives on the y rail; front = -y (mooring), back = +y -->
    <body name="drive_front" pos="0 -0.635 -0.04">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.01 0.006 0.01"/>
      <joint name="drive_front_slide" class="wagon" axis="0 1 0" range="-0.845 0.35" margin="0.03" frictionloss="5.0"/>
      <geom name="drive_front_wagon" class="wagon" size="0.06 0.1 0.03" rgba="0.1 0.3 0.8 1"/>
      <site name="drive_front_hook" class="hook" pos="0 0.1 0.04"/>
    </body>
    <body name="drive_back" pos="0 0.635 -0.04">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.01 0.006 0.01"/>
      <joint name="drive_back_slide" class="wagon" axis="0 1 0" range="-0.35 0.845" margin="0.03" frictionloss="5.0"/>
      <geom name="drive_back_wagon" class="wagon" size="0.06 0.1 0.03" rgba="0.1 0.6 0.3 1"/>
      <site name="drive_back_hook" class="hook" pos="0 -0.1 0.04"/>
    </body>

    <!-- surge yoke: 1 kg plate with the carriage's y rail [assumption]; the surge friction of
         the 1-DOF carriage acts here, on the x rail that carries everything -->
    <body name="surge_yoke" pos="0 0 0">
      <inertial pos="0 0 0" mass="1.0" diaginertia="0.004 0.002 0.005"/>
      <joint name="surge_yoke_slide" class="wagon" range="-0.45 0.45" margin="0.03" frictionloss="3.40"/>
      <geom name="surge_yoke_plate" class="wagon" size="0.1 0.12 0.01" rgba="0.6 0.6 0.6 1"/>
      <site name="surge_yoke_hook_left" class="hook" pos="-0.1 0 0.04"/>
      <site name="surge_yoke_hook_right" class="hook" pos="0.1 0 0.04"/>
      <!-- the carriage, 15 kg as the 1-DOF rig's [8.1.2], on the yoke's y rail with the same
           friction as on the x rail [assumption: duplicated rail] -->
      <body name="carriage" pos="0 0 0.03">
        <inertial pos="0 0 0" mass="15.0" diaginertia="0.06 0.1 0.1"/>
        <joint name="carriage_sway" class="wagon" axis="0 1 0" range="-0.45 0.45" margin="0.03" frictionloss="3.40"/>
        <geom name="carriage_wagon" class="wagon" size="0.1 0.08 0.04" rgba="0.9 0.5 0.1 1"/>
      </body>
    </body>

    <!-- sway yoke: 1 kg [assumption], on its y rail; the carriage rolls along its x rail on
         rollers of negligible friction [assumption] -->
    <body name="sway_yoke" pos="0 0 -0.04">
      <inertial pos="0 0 0" mass="1.0" diaginertia="0.002 0.004 0.005"/>
      <joint name="sway_yoke_slide" class="wagon" axis="0 1 0" range="-0.45 0.45" margin="0.03" frictionloss="0"/>
      <geom name="sway_yoke_plate" class="wagon" size="0.12 0.1 0.01" rgba="0.6 0.6 0.6 1"/>
      <site name="sway_yoke_hook_front" class="hook" pos="0 -0.1 0.04"/>
      <site name="sway_yoke_hook_back" class="hook" pos="0 0.1 0.04"/>
    </body>
  </worldbody>

  <equality>
    <!-- the sway yoke moves with the carriage's sway (the rollers on its x rail) -->
    <joint name="sway_yoke_follows_carriage" joint1="sway_yoke_slide" joint2="carriage_sway"
           polycoef="0 1 0 0 0" solref="0.002 1"/>
  </equality>

  <tendon>
    <spatial name="spring_left" class="spring" springlength="0.1015">
      <site site="drive_left_hook"/>
      <site site="surge_yoke_hook_left"/>
    </spatial>
    <spatial name="spring_right" class="spring" springlength="0.1015">
      <site site="surge_yoke_hook_right"/>
      <site site="drive_right_hook"/>
    </spatial>
    <spatial name="spring_front" class="spring" springlength="0.1015">
      <site site="drive_front_hook"/>
      <site site="sway_yoke_hook_front"/>
    </spatial>
    <spatial name="spring_back" class="spring" springlength="0.1015">
      <site site="sway_yoke_hook_back"/>
      <site site="drive_back_hook"/>
    </spatial>
  </tendon>

  <actuator>
    <general name="drive_left_motor" joint="drive_left_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="drive_right_motor" joint="drive_right_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="drive_front_motor" joint="drive_front_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="drive_back_motor" joint="drive_back_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <!-- static friction per axis (rthmt_mj/rig/friction.py), as carriage_stiction in rig.xml -->
    <general name="surge_stiction" joint="surge_yoke_slide" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0"/>
    <general name="sway_stiction" joint="carriage_sway" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0"/>
  </actuator>

  <sensor>
    <jointpos name="carriage_surge_position" joint="surge_yoke_slide"/>
    <jointpos name="carriage_sway_position" joint="carriage_sway"/>
    <jointpos name="drive_left_position" joint="drive_left_slide"/>
    <jointpos name="drive_right_position" joint="drive_right_slide"/>
    <jointpos name="drive_front_position" joint="drive_front_slide"/>
    <jointpos name="drive_back_position" joint="drive_back_slide"/>
    <tendonpos name="spring_left_length" tendon="spring_left"/>
    <tendonpos name="spring_right_length" tendon="spring_right"/>
    <tendonpos name="spring_front_length" tendon="spring_front"/>
    <tendonpos name="spring_back_length" tendon="spring_back"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
